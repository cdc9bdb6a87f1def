"""Field output for ParaView: per output angle, the deformed cartilage (displacement with 3
components, contact pressure, von Mises and hydrostatic stress) and, as line cells, the
humeral head outline and the muscle paths; a PVD index makes the series one time-series
(time = abduction angle in degrees). Written with meshio (VTU)."""

from __future__ import annotations

from pathlib import Path

import meshio
import numpy as np

from ..core.muscles import MUSCLES
from ..shoulder2d.fe_parts import MiddleDeltoid


def _pad3(x):
    x = np.asarray(x, dtype=float).reshape(-1, 2)
    return np.column_stack([x, np.zeros(len(x))])


def cartilage_vtu(model, u, alpha_deg, path) -> None:
    cart = model.cartilage
    cont = cart.cont
    mesh = cont.mesh
    d = cont.node_dofs(np.arange(mesh.nvertices))
    disp = np.column_stack([u[d[:, 0]], u[d[:, 1]]])
    st = model.system.state(u, model.step(alpha_deg))
    pressure = np.zeros(mesh.nvertices)
    pressure[cart.surface] = cart.pressures(st)
    s = cont.element_stresses(u)
    m = meshio.Mesh(_pad3(mesh.p.T + disp), [("quad", mesh.t.T)],
                    point_data={"displacement_mm": _pad3(disp), "contact_pressure_MPa": pressure},
                    cell_data={"von_mises_MPa": [s["von_mises"]], "hydrostatic_MPa": [s["hydrostatic"]],
                               "J": [s["J"]]})
    meshio.write(path, m)


def bodies_vtu(model, u, alpha_deg, path) -> None:
    """Head outline and muscle paths (chains and ratio-element pairs) as line cells, with a
    cell field 'muscle' (index in MUSCLES, -1 for the head)."""
    st = model.system.state(u, model.step(alpha_deg))
    x = st.x
    pts: list[np.ndarray] = []
    lines: list[list[int]] = []
    tag: list[int] = []

    def polyline(p, label):
        start = int(sum(len(q) for q in pts))
        pts.append(np.asarray(p))
        lines.extend([[start + k, start + k + 1] for k in range(len(p) - 1)])
        tag.extend([label] * (len(p) - 1))

    c = x[model.centre]
    ang = np.linspace(0, 2 * np.pi, 97)
    r = model.fe.head_radius_mm
    polyline(c + r * np.stack([np.cos(ang), np.sin(ang)], axis=1), -1)
    polyline(MiddleDeltoid.path(model, x), 0)
    if model.ss_chain is not None:
        polyline(np.vstack([model.ss_chain.polyline(x), x[model.origin_pts["SS"]]]), 3)
    for name in MUSCLES[1:]:
        if name != "SS":
            polyline(np.vstack([x[model.insertion_pts[name]], x[model.origin_pts[name]]]), MUSCLES.index(name))
    m = meshio.Mesh(_pad3(np.vstack(pts)), [("line", np.array(lines))], cell_data={"muscle": [np.array(tag)]})
    meshio.write(path, m)


def write_fields(model, sweep, out_dir) -> list[Path]:
    """One cartilage and one bodies file per converged angle, plus fields.pvd."""
    out = Path(out_dir) / "fields"
    out.mkdir(parents=True, exist_ok=True)
    entries, written = [], []
    for k, (row, u) in enumerate(zip(sweep.rows, sweep.states)):
        a = row["alpha_deg"]
        names = []
        if model.cartilage is not None:
            names.append(("cartilage", f"cartilage_{k:04d}.vtu"))
            cartilage_vtu(model, u, a, out / names[-1][1])
        names.append(("bodies", f"bodies_{k:04d}.vtu"))
        bodies_vtu(model, u, a, out / names[-1][1])
        for part, (_label, fname) in enumerate(names):
            entries.append(f'    <DataSet timestep="{a:g}" group="" part="{part}" file="fields/{fname}"/>')
            written.append(out / fname)
    pvd = Path(out_dir) / "fields.pvd"
    pvd.write_text('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n'
                   + "\n".join(entries) + "\n  </Collection>\n</VTKFile>\n")
    return written + [pvd]
