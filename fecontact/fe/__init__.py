"""The finite-element kernel: points and rigid bodies as kinematic maps, components that
each contribute a residual and a Jacobian (continuum, trusses, contact, loads, the ratio
element, constraints), their assembly into one coupled system, and the Newton solver.
None of it knows about shoulders: ``fecontact.models`` composes it."""
