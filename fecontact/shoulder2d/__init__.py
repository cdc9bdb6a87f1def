"""The 2D shoulder of Terrier et al. 2008: abduction in the scapular plane with six muscles
whose forces keep prescribed ratios to the middle deltoid.

- ``algebraic``: the closed-form ball-socket model (the paper's Appendix A);
- ``fe_model`` and ``fe_parts``: the finite-element ball-socket (BS) and articular-contact
  (AC) models, built from parts (muscle chains, ratio element, loads, cartilage layer);
- ``parameters``, ``fe_parameters``: Table A1 and the finite-element settings.

Units: mm, N, MPa and s inside and in files; angles in degrees at every user-facing
boundary (radians inside). Frame fixed to the scapula, origin at the humeral head centre at
rest, x lateral (the glenoid faces +x), y superior.
"""
