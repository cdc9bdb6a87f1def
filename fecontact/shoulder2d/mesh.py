"""The glenoid cartilage layer: generation, files, and checks.

The layer lies between the articular circle (radius R_a, centre (R_a - R_h, 0): it touches
the head of radius R_h centred at O at the glenoid middle) and the bone circle (radius R_b,
through (-R_h - t_mid, 0)), limited by two radial lines through the articular centre at
+-rim_angle from the -x direction. It is meshed with 4-node quadrilaterals (counter-
clockwise) on radial lines. Boundaries: ``articular``, ``bone``, ``superior_rim``,
``inferior_rim``.

Files are meshio-readable VTU (scikit-fem's boundary encoding in the cell data); loading
checks the cell type, orientation and Jacobians and names what is wrong.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import meshio
import numpy as np
from skfem import MeshQuad

from ..errors import InputError

BOUNDARIES = ("articular", "bone", "superior_rim", "inferior_rim")


@dataclass(frozen=True)
class LayerGeometry:
    head_radius_mm: float = 24.0
    articular_radius_mm: float = 26.0
    bone_radius_mm: float = 30.0
    mid_thickness_mm: float = 2.0
    rim_angle_deg: float = 33.0

    @property
    def articular_centre(self) -> np.ndarray:
        return np.array([self.articular_radius_mm - self.head_radius_mm, 0.0])

    @property
    def bone_centre(self) -> np.ndarray:
        return np.array([self.bone_radius_mm - self.head_radius_mm - self.mid_thickness_mm, 0.0])

    @classmethod
    def from_fe(cls, fe) -> LayerGeometry:
        return cls(fe.head_radius_mm, fe.articular_radius_mm, fe.bone_radius_mm,
                   fe.cartilage_mid_mm, fe.rim_angle_deg)

    def bone_distance(self, phi) -> np.ndarray:
        """Distance from the articular centre to the bone circle along direction phi."""
        e = np.stack([np.cos(phi), np.sin(phi)], axis=-1)
        d = self.articular_centre - self.bone_centre
        b = e @ d
        return -b + np.sqrt(b * b - (d @ d - self.bone_radius_mm**2))


def cartilage_mesh(size_mm: float = 0.7, geometry: LayerGeometry | None = None, grading: float = 1.0) -> MeshQuad:
    """Structured quadrilateral mesh of the layer with average element size ``size_mm``.
    ``grading`` > 1 concentrates the radial layers at the articular surface."""
    g = geometry or LayerGeometry()
    rim = np.radians(g.rim_angle_deg)
    n_phi = max(2, int(round(2 * rim * g.articular_radius_mm / size_mm)))
    n_r = max(1, int(round(g.mid_thickness_mm / size_mm)))
    phi = np.pi - rim + np.linspace(0.0, 2 * rim, n_phi + 1)           # superior -> inferior
    s = np.linspace(0.0, 1.0, n_r + 1) ** grading
    rho = g.articular_radius_mm + np.outer(g.bone_distance(phi) - g.articular_radius_mm, s)
    x = g.articular_centre[0] + rho * np.cos(phi)[:, None]
    y = g.articular_centre[1] + rho * np.sin(phi)[:, None]
    p = np.stack([x.ravel(), y.ravel()])
    idx = np.arange((n_phi + 1) * (n_r + 1)).reshape(n_phi + 1, n_r + 1)
    t = np.stack([idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, 1:].ravel(), idx[1:, :-1].ravel()])
    if _signed_areas(p, t).min() < 0:
        t = t[::-1]
    return tag_boundaries(MeshQuad(p, t), g)


def tag_boundaries(mesh: MeshQuad, g: LayerGeometry, tol: float = 1e-7) -> MeshQuad:
    """Tag the facets whose two nodes both lie on a boundary curve."""
    ca, cb = g.articular_centre, g.bone_centre
    rim = np.radians(g.rim_angle_deg)
    x = mesh.p

    def circle(c, r):
        return np.abs(np.hypot(x[0] - c[0], x[1] - c[1]) - r) < tol * r

    def radial(sign):
        d = np.array([np.cos(np.pi - sign * rim), np.sin(np.pi - sign * rim)])
        return np.abs((x[0] - ca[0]) * d[1] - (x[1] - ca[1]) * d[0]) < tol * g.bone_radius_mm

    on = {"articular": circle(ca, g.articular_radius_mm), "bone": circle(cb, g.bone_radius_mm),
          "superior_rim": radial(1), "inferior_rim": radial(-1)}
    boundary_facets = mesh.boundary_facets()
    f = mesh.facets[:, boundary_facets]
    return mesh.with_boundaries({k: boundary_facets[v[f[0]] & v[f[1]]] for k, v in on.items()})


def _signed_areas(p, t) -> np.ndarray:
    x, y = p[0][t], p[1][t]
    return 0.5 * (x[0] * y[1] - x[1] * y[0] + x[1] * y[2] - x[2] * y[1]
                  + x[2] * y[3] - x[3] * y[2] + x[3] * y[0] - x[0] * y[3])


def check_mesh(mesh: MeshQuad, source: str = "mesh", boundaries=BOUNDARIES) -> MeshQuad:
    """Counter-clockwise elements with positive Jacobians at every corner (hence convex),
    finite coordinates, and the named boundaries present; InputError otherwise."""
    p, t = mesh.p, mesh.t
    if not np.all(np.isfinite(p)):
        raise InputError(source, "node coordinates are not all finite")
    # corner Jacobians: cross products of the two edges at each corner
    for k in range(4):
        a, b, c = t[k - 1], t[k], t[(k + 1) % 4]
        e1, e2 = p[:, c] - p[:, b], p[:, a] - p[:, b]
        det = e1[0] * e2[1] - e1[1] * e2[0]
        bad = np.nonzero(det <= 0)[0]
        if bad.size:
            raise InputError(source, f"element {bad[0]} is clockwise, degenerate or not convex "
                             f"(corner Jacobian {det[bad[0]]:.3g} at node {b[bad[0]]}); elements "
                             "must be counter-clockwise quadrilaterals with positive Jacobians")
    missing = [b for b in boundaries if b not in (mesh.boundaries or {}) or len(mesh.boundaries[b]) == 0]
    if missing:
        raise InputError(source, f"boundary {missing[0]!r} is missing; required: {', '.join(boundaries)}")
    return mesh


def save_mesh(mesh: MeshQuad, path) -> None:
    """Write the mesh (meshio format from the suffix; VTU for the shipped meshes) with its
    boundaries in scikit-fem's cell-data encoding, points padded to 3D."""
    from skfem.io.meshio import to_meshio

    m = to_meshio(mesh)
    m.points = np.column_stack([m.points[:, :2], np.zeros(len(m.points))])
    meshio.write(str(path), m)


def load_mesh(path, boundaries=BOUNDARIES) -> MeshQuad:
    """Read a quadrilateral mesh file (any meshio format with quad cells) and check it."""
    path = Path(path)
    try:
        m = meshio.read(path)
    except FileNotFoundError:
        raise InputError("mesh", f"{path}: no such file") from None
    except (Exception, SystemExit) as err:         # meshio raises (or exits) on broken files
        raise InputError("mesh", f"{path}: cannot be read as a mesh ({type(err).__name__}: {err})") from None
    if "quad" not in m.cells_dict:
        kinds = ", ".join(m.cells_dict) or "none"
        raise InputError("mesh", f"{path}: no 4-node quadrilateral cells (found: {kinds})")
    from skfem.io.meshio import from_meshio

    if m.points.shape[1] == 3:
        if np.any(m.points[:, 2] != 0):
            raise InputError("mesh", f"{path}: not a plane mesh (non-zero z coordinates)")
        m.points = m.points[:, :2]
    try:
        mesh = from_meshio(m)
    except Exception as err:
        raise InputError("mesh", f"{path}: inconsistent mesh ({type(err).__name__}: {err})") from None
    if not isinstance(mesh, MeshQuad):
        raise InputError("mesh", f"{path}: expected a quadrilateral mesh, got {type(mesh).__name__}")
    return check_mesh(mesh, str(path), boundaries)


def tributary_lengths(x) -> np.ndarray:
    """Half the lengths of the two segments beside each node of an ordered polyline (n, 2)."""
    seg = np.linalg.norm(np.diff(np.asarray(x, dtype=float), axis=0), axis=1)
    out = np.zeros(len(seg) + 1)
    out[:-1] += seg / 2
    out[1:] += seg / 2
    return out


def node_set(mesh: MeshQuad, boundary: str) -> np.ndarray:
    """Nodes of a tagged boundary, sorted."""
    return np.unique(mesh.facets[:, mesh.boundaries[boundary]])
