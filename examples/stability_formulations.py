"""Stability formulations of seed 002 on the Orthoload S8R lateral raise (3D model of seed
000, recorded kinematics, 2.4 kg dumbbell): GH force against the in vivo force, and where it
points on the glenoid. Run: python examples/stability_formulations.py"""

import numpy as np

from fecontact.shoulder3d.orthoload import measured, subject_parameters, task_motion
from fecontact.stability.formulations import Stability
from fecontact.studies.stability3d import run_stability_3d

p = subject_parameters()                       # 830 N subject, arm scaled, dumbbell at the hand
motion = task_motion("lateral", every=2)       # every other frame of the 50 Hz kinematics
meas = measured("lateral", motion.t)
in_vivo = 100 * meas.magnitude / p.body_weight_N

print("formulation   RMSE(%BW)  peak(%BW)  median r_sc  frames inside the 0.5 circle")
for name in ("none", "circle", "planar", "curve"):
    table, _ = run_stability_3d(p, motion, Stability(name))
    err = 100 * table["R_BW"] - in_vivo
    print(f"{name:12s} {np.sqrt(np.mean(err**2)):10.1f} {100 * table['R_BW'].max():10.0f} "
          f"{np.median(table['r_sc']):12.2f} {100 * table['inside_circle'].mean():10.0f} %")
print(f"in vivo peak {in_vivo.max():.0f} %BW")
