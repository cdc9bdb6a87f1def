"""What every family shares: the six muscles' names, the joint-force conventions (contact
angle, stability ratio, the split into glenoid compression and shear), plane geometry and
the checks of user input."""
