"""Run the 3D recruitment over a motion: the per-frame table (time, angles, Q, muscle forces
and % Fmax, reaction in thorax and glenoid frames, %BW, direction on the glenoid plane,
stability ratio, solve time)."""

from __future__ import annotations

import time

import numpy as np

from ..models.recruitment3d import glenoid_frame, recruit
from ..movements import Motion
from ..parameters import MUSCLES
from ..parameters3d import Shoulder3DParameters


def run_motion(p: Shoulder3DParameters, motion: Motion) -> tuple[dict, dict]:
    cols = {k: [] for k in (["time_s", "phi_deg", "theta_deg", "psi_deg", "Q_phi_Nm", "Q_theta_Nm", "Q_psi_Nm"]
                            + [f"F_{m}_N" for m in MUSCLES] + [f"F_{m}_pct_Fmax" for m in MUSCLES]
                            + ["R_x_N", "R_y_N", "R_z_N", "R_N", "R_BW", "R_compression_N",
                               "R_superior_N", "R_anterior_N", "glenoid_si", "glenoid_ap",
                               "stability_ratio", "status_ok", "solve_ms"])}
    infeasible = []
    t0 = time.perf_counter()
    for k in range(len(motion.t)):
        q, qd, qdd = motion.q[k], motion.qdot[k], motion.qddot[k]
        fr = recruit(p, q, qd, qdd)
        g = glenoid_frame(p, q[1])
        R = fr.reaction
        comp, sup, ant = R @ g[2], R @ g[0], R @ g[1]
        vals = ([motion.t[k]] + list(np.degrees(q)) + list(fr.Q) + list(fr.forces)
                + list(100 * fr.forces / p.fmax) + list(R) + [np.linalg.norm(R), np.linalg.norm(R) / p.body_weight_N,
                                                            comp, sup, ant, -sup / comp, -ant / comp,
                                                            np.hypot(sup, ant) / comp if comp > 0 else np.inf,
                                                            float(fr.status == "ok"), 1e3 * fr.solve_s])
        for key, v in zip(cols, vals):
            cols[key].append(v)
        if fr.status != "ok":
            infeasible.append((float(motion.t[k]), fr.status))
    table = {k: np.array(v, dtype=float) for k, v in cols.items()}
    meta = {"motion": motion.name, "frames": len(motion.t), "infeasible_frames": infeasible,
            "wall_s": time.perf_counter() - t0}
    return table, meta
