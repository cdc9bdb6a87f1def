"""The 3D rigid shoulder of Terrier et al. 2010: inverse dynamics of the arm, spherical
muscle wrapping, and pseudo-inverse plus null-space muscle recruitment; recorded motions
(OpenSim ``.mot``) and the Orthoload S8R data mapped onto it.

Units: SI inside (m, kg, N, N m, s). Table 1's muscle coordinates and wrap radii are given
in mm and PCSA in cm^2, as printed, and converted to m where the geometry is computed; segment
lengths are in m. Angles are in degrees at every user-facing boundary (motion files,
tables), radians inside. Axes (Table 1): X lateral, Y anterior, Z superior.
"""
