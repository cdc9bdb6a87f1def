"""The glenohumeral stability formulations of Hasan et al. 2025 in static-optimisation
muscle recruitment: ``formulations`` (parameters and the geometry of perimeters and the
cavity), ``registry`` (one class per formulation), ``problem`` (the frame's problem and its
building blocks) and ``frame`` (one frame on the convex or the nonlinear path).

Units: forces in N, moments in N m; the glenoid geometry (head-to-glenoid distance, height,
depth) in mm; directions as ratios of shear to compression.
"""
