"""What the cartilage sees of a recruitment on an OpenSim model (the one-way coupling): the
3D glenoid cap of ``fecontact.contact3d`` placed in the glenoid frame of the model's markers
(its middle on the cavity's axis, its axes the markers' superior, anterior and outward
normal), the head a sphere of the subject's radius centred at ``HumHead_Center``, loaded
per frame by the frame's glenohumeral force; the head translates until the deformed
cartilage carries it (``contact3d.loaded_head``).

The cap: the subject's head radius (``osim.glenoid.head_radius_mm``), the 3D model's
radial mismatch and thickness (articular radius R + 2 mm, bone radius R + 6 mm, 2 mm thick:
Terrier et al. 2008's 24, 26, 30 mm), the mean glenoid outline of Iannotti et al. 1992
(39 mm high, 29 mm wide), untilted, since the markers' frame is the glenoid's own. Units:
the cap is in mm and N like the rest of ``contact3d``; the OpenSim model's metres stay in
``osim``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..contact3d.cap_mesh import cap_mesh
from ..contact3d.cap_part import CapSurface
from ..contact3d.loaded_head import LoadedHead, LoadedHeadSweep
from ..contact3d.parameters import Contact3DParameters
from ..core.columns import OSIM_CONTACT

IANNOTTI_OUTLINE_MM = (39.0, 29.0)
"""The mean glenoid's height and width (Iannotti et al. 1992)."""
CONTACT_COLUMNS = OSIM_CONTACT
"""What the cartilage adds to a recruitment's table."""
NO_FORCE = "no joint force: the recruitment has no solution at this frame"


def subject_cap(head_radius_mm: float, base: Contact3DParameters | None = None,
                outline_mm: tuple[float, float] = IANNOTTI_OUTLINE_MM) -> Contact3DParameters:
    """The 3D model's parameters with the cap of a subject's head (see the module's docstring).

    Parameters
    ----------
    head_radius_mm : float
        The subject's humeral head radius (mm).
    base : Contact3DParameters, optional
        Where the material, the mesh size, the radial mismatch, the thickness and the solver
        settings come from (default: the 3D model's defaults).
    outline_mm : tuple of 2 float, optional
        The glenoid's height and width (mm; default Iannotti et al. 1992's mean).

    Returns
    -------
    Contact3DParameters
        ``base`` with the cap of that head: articular and bone radii offset as in ``base``,
        the outline, no tilt.
    """
    base = base or Contact3DParameters()
    g = base.cap
    mismatch, bone = g.articular_radius_mm - g.head_radius_mm, g.bone_radius_mm - g.head_radius_mm
    cap = replace(g, head_radius_mm=head_radius_mm, articular_radius_mm=head_radius_mm + mismatch,
                  bone_radius_mm=head_radius_mm + bone, height_mm=float(outline_mm[0]),
                  width_mm=float(outline_mm[1]), inclination_deg=0.0, version_deg=0.0)
    return replace(base, cap=cap)


def load_on_glenoid(frame, compression, superior, anterior) -> np.ndarray:
    """The load on the glenoid as vectors of the cap's frame, from its glenoid-frame components.

    Parameters
    ----------
    frame : array_like, shape (3, 3)
        The glenoid frame: rows superior, anterior, outward normal.
    compression, superior, anterior : array_like, shape (n,)
        The load's components (N; compression > 0 pushes the head into the cavity).

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        The load on the glenoid (N), which is the pull on the head's centre.
    """
    f = np.asarray(frame, dtype=float)
    return (np.asarray(superior)[:, None] * f[0] + np.asarray(anterior)[:, None] * f[1]
            - np.asarray(compression)[:, None] * f[2])


@dataclass
class CartilageResponse:
    """The one-way solution.

    Parameters
    ----------
    columns : dict
        ``CONTACT_COLUMNS``, one row per frame of the recruitment (NaN and
        ``contact_converged`` 0 where the cap holds no solution).
    failures : dict
        Frame index -> why it has no solution.
    model : LoadedHead or None
        The model (for the figures and the field files); None without a frame to solve.
    sweep : LoadedHeadSweep or None
        Its sweep.
    head_radius_mm : float
        The head's radius (mm).
    """

    columns: dict
    failures: dict
    model: LoadedHead | None
    sweep: LoadedHeadSweep | None
    head_radius_mm: float

    @property
    def success(self) -> bool:
        """Whether every frame has a solution."""
        return not self.failures


def cartilage_response(table: dict, head_radius_mm: float, params: Contact3DParameters | None = None,
                       on_frame=None) -> CartilageResponse:
    """The glenoid cap under every frame's joint force of a recruitment (the one-way coupling).

    Parameters
    ----------
    table : dict
        The recruitment's columns: ``time_s`` (s) and the load on the glenoid in the
        markers' frame, ``F_GH_compression_N``, ``F_GH_superior_N``, ``F_GH_anterior_N`` (N;
        NaN where the recruitment has no solution).
    head_radius_mm : float
        The subject's head radius (mm), e.g. ``fecontact.osim.glenoid.head_radius_mm``.
    params : Contact3DParameters, optional
        The material, mesh size and solver settings (``subject_cap``).
    on_frame : callable, optional
        ``on_frame(row)`` after each solved frame (a progress bar).

    Returns
    -------
    CartilageResponse
        The contact columns per frame, the frames without a solution and why, the model and
        its sweep.
    """
    params = subject_cap(head_radius_mm, params)
    t = np.asarray(table["time_s"], dtype=float)
    comp, sup, ant = (np.asarray(table[f"F_GH_{k}_N"], dtype=float) for k in ("compression", "superior", "anterior"))
    have = np.isfinite(comp) & np.isfinite(sup) & np.isfinite(ant)
    failures = {int(k): NO_FORCE for k in np.flatnonzero(~have)}
    columns = {c: np.full(len(t), np.nan) for c in CONTACT_COLUMNS}
    columns["contact_converged"] = np.zeros(len(t))
    if not have.any():
        return CartilageResponse(columns, failures, None, None, head_radius_mm)
    surface = CapSurface.from_cap(cap_mesh(params.cap))
    index = np.flatnonzero(have)
    model = LoadedHead(params, t[index], load_on_glenoid(surface.frame, comp[index], sup[index], ant[index]),
                       cap=surface)
    sweep = model.solve(on_frame)
    failures.update({int(index[k]): why for k, why in sweep.failures.items()})
    row_of = {float(r["time_s"]): r for r in sweep.rows}
    for k in index:
        row = row_of.get(float(t[k]))
        if row is None:
            continue
        for c in CONTACT_COLUMNS[:-1]:
            columns[c][k] = row[c]
        columns["contact_converged"][k] = 1.0
    return CartilageResponse(columns, dict(sorted(failures.items())), model, sweep, head_radius_mm)
