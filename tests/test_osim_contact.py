"""What the cartilage sees of a recruitment (one-way): the 3D cap under a sequence of joint
forces, placed in the glenoid frame of an OpenSim model's markers with the subject's head."""

from __future__ import annotations

import numpy as np
import pytest

from fecontact.contact3d.cap_geometry import CapGeometry
from fecontact.contact3d.loaded_head import HeadLoad, LoadedHead
from fecontact.contact3d.parameters import Contact3DParameters
from fecontact.errors import InputError
from fecontact.fe.fdcheck import directional_error, jacobian_error
from fecontact.osim.glenoid import head_radius_mm
from fecontact.osim.tasks import model_path
from fecontact.studies.osim_contact import NO_FORCE, cartilage_response, load_on_glenoid, subject_cap

RADIUS = 24.578322293452427
"""The shipped models' ``hhead`` wrap sphere (m 0.024578322293452425 in the files)."""
COARSE = Contact3DParameters(cap=CapGeometry(mesh_size_mm=2.0))
"""The cap meshed at 2 mm (the default 1 mm in the slow tests and the command)."""


def test_the_head_radius_is_the_models_head_sphere(tmp_path):
    for task in ("lateral", "anterior", "posterior"):
        assert head_radius_mm(model_path(task)) == pytest.approx(RADIUS, rel=1e-12)
    bare = tmp_path / "bare.osim"
    bare.write_text('<OpenSimDocument><Model><BodySet><objects><Body name="humerus"/></objects></BodySet>'
                    '<MarkerSet><objects><Marker name="HumHead_Center"><socket_parent_frame>/bodyset/humerus'
                    '</socket_parent_frame><location>0 0 0</location></Marker></objects></MarkerSet></Model>'
                    '</OpenSimDocument>')
    with pytest.raises(InputError, match="no wrap sphere"):
        head_radius_mm(bare)
    (tmp_path / "junk.osim").write_text("<not xml")
    with pytest.raises(InputError, match="cannot read"):
        head_radius_mm(tmp_path / "junk.osim")


@pytest.fixture(scope="module")
def loaded():
    """Six frames: compression 300 to 550 N, a superior then anterior shear; frame 3 pulls
    the head off the glenoid, frame 4 drives it over the superior rim (shear twice the
    compression)."""
    params = subject_cap(RADIUS, COARSE)
    t = np.arange(6) * 0.02
    comp = np.array([300.0, 350.0, 400.0, -50.0, 450.0, 550.0])
    sup = np.array([30.0, 60.0, 80.0, 0.0, 900.0, 40.0])
    ant = np.array([0.0, -20.0, 10.0, 0.0, 0.0, 60.0])
    from fecontact.contact3d.cap_mesh import cap_mesh
    from fecontact.contact3d.cap_part import CapSurface

    surface = CapSurface.from_cap(cap_mesh(params.cap))
    model = LoadedHead(params, t, load_on_glenoid(surface.frame, comp, sup, ant), cap=surface)
    return model, model.solve(), (comp, sup, ant)


def test_every_frame_is_solved_or_reported_with_its_reason(loaded):
    model, sweep, _ = loaded
    assert not sweep.success
    assert set(sweep.failures) == {3, 4}
    assert "pulls the head off the glenoid" in sweep.failures[3]
    assert "superior" in sweep.failures[4]
    assert [r["time_s"] for r in sweep.rows] == pytest.approx([0.0, 0.02, 0.04, 0.1])


def test_the_contact_force_is_the_applied_force(loaded):
    model, sweep, _ = loaded
    for row in sweep.rows:
        assert row["contact_force_error"] < 1e-6
    p = np.array([r["contact_force_N"] for r in sweep.rows])
    assert np.all(p > 290.0)


def test_the_head_moves_along_the_shear_and_into_the_cap(loaded):
    model, sweep, (comp, sup, ant) = loaded
    rows = {round(r["time_s"] / 0.02): r for r in sweep.rows}
    for k, row in rows.items():
        assert np.sign(row["translation_si_mm"]) == np.sign(sup[k])
        theta = np.arctan(np.hypot(sup[k], ant[k]) / comp[k])
        assert row["translation_ml_mm"] < 2.0 * (1.0 - np.cos(theta))   # below a rigid socket's rise: pressed in
        assert row["contact_area_mm2"] > 50.0 and row["max_pressure_MPa"] > 0.5
    assert rows[2]["translation_si_mm"] > rows[0]["translation_si_mm"]   # more shear, more translation
    assert rows[5]["translation_ap_mm"] > 0.0 > rows[1]["translation_ap_mm"]


def test_the_jacobian_of_the_loaded_head(loaded):
    model, sweep, _ = loaded
    u = sweep.states[-1]
    step = model.step(sweep.rows[-1]["time_s"])
    rng = np.random.default_rng(5)
    for state in (u, u + rng.normal(scale=1e-3, size=u.shape) * (np.abs(u) > 0)):
        v = rng.normal(size=model.system.n) * np.where(np.abs(state) > 1.0, np.abs(state), 1.0) * 1e-2
        assert directional_error(model.system, state, step, v) < 1e-6
        cols = np.concatenate([model.head_dofs, model.cartilage.contact.mult[:5]])
        assert jacobian_error(model.system, state, step, columns=cols) < 1e-6


def test_a_recruitment_table_gets_the_contact_columns():
    t = np.arange(3) * 0.02
    table = {"time_s": t, "F_GH_compression_N": np.array([400.0, np.nan, 420.0]),
             "F_GH_superior_N": np.array([40.0, np.nan, 50.0]), "F_GH_anterior_N": np.array([0.0, np.nan, 5.0])}
    res = cartilage_response(table, RADIUS, COARSE)
    assert res.failures == {1: NO_FORCE}
    assert res.columns["contact_converged"].tolist() == [1.0, 0.0, 1.0]
    assert np.isnan(res.columns["translation_si_mm"][1])
    assert np.all(res.columns["translation_si_mm"][[0, 2]] > 0)
    assert res.model.params.cap.head_radius_mm == RADIUS
    assert res.model.params.cap.articular_radius_mm == pytest.approx(RADIUS + 2.0)


def test_a_force_beyond_the_rim_is_refused_from_its_direction(loaded):
    """The frictionless contact's resultant passes through the head centre: a force whose
    line meets the articular sphere well beyond the rim has no equilibrium (no Newton)."""
    model, _, _ = loaded
    f = model.surface.frame
    rim = {"superior": f[0], "anterior": f[1], "inferior": -f[0], "posterior": -f[1]}
    saved = model.loads[0].copy()
    try:
        for name, axis in rim.items():
            for angle, refused in ((30.0, False), (75.0, True)):
                a = np.radians(angle)
                model.loads[0] = 400.0 * (-np.cos(a) * f[2] + np.sin(a) * axis)
                why = model.beyond_rim(0)
                assert (why is not None) == refused, (name, angle, why)
                if refused:
                    assert f"beyond the {name} rim" in why
        model.loads[0] = 400.0 * f[2]                          # pulls the head away
        assert "pulls the head off" in model.beyond_rim(0)
    finally:
        model.loads[0] = saved


def test_only_frames_well_inside_the_rim_are_released_by_the_spring(loaded):
    """The holding spring is tried only where the force points at least 15 deg inside the
    rim: a 6 deg force yes; one pulling the head off, or twice as much shear as compression,
    no."""
    model, _, _ = loaded
    assert model.well_inside(0) and model.well_inside(5)
    assert not model.well_inside(3) and not model.well_inside(4)


def test_the_held_seat_finds_the_head_the_holding_spring_releases(loaded):
    """A frame seated from the cap held where its load seats the head (``seat_centre``, then
    Newton with the head freed) is the frame the holding spring releases into contact (the
    old way, 12 stages): the same head centre to 1e-6 mm, in a fraction of the iterations.
    The held guess alone carries the frame's load to within 1 deg and 3 % (0.1 to 0.5 deg and
    0.01 to 1.5 % measured)."""
    model, _, _ = loaded
    t = float(model.times[5])
    held, held_its, why = model._seat_held(5)
    assert why is None
    spring, spring_its, why = model.seat(t, model._seating())
    assert why is None
    assert np.allclose(held[model.head_dofs], spring[model.head_dofs], atol=1e-6)
    assert held_its < 0.5 * spring_its
    for k in (0, 1, 2, 5):
        u, _, why = model.hold(model.seat_centre(model.loads[k]), model.rest())
        assert why is None
        carried = model.system.residual(u, HeadLoad(0.0, np.zeros(3)))[model.head_dofs]
        want = model.loads[k]
        angle = np.degrees(np.arccos(carried @ want / np.linalg.norm(carried) / np.linalg.norm(want)))
        assert angle < 1.0 and abs(np.linalg.norm(carried) / np.linalg.norm(want) - 1.0) < 0.03


def test_a_first_frame_near_the_rim_is_not_released_by_the_spring(monkeypatch):
    """Without a converged frame before it, a frame whose force points less than 15 deg
    inside the rim is only held where its load seats it (the spring's twelve stages would
    spend seconds to find the same failure): a 42 deg superior force (rim at 45 deg) is
    reported with that reason, and the 10 deg frame after it is seated by holding alone."""
    params = subject_cap(RADIUS, COARSE)
    from fecontact.contact3d.cap_mesh import cap_mesh
    from fecontact.contact3d.cap_part import CapSurface

    surface = CapSurface.from_cap(cap_mesh(params.cap))
    angles = np.radians([42.0, 10.0])
    f = surface.frame
    loads = 400.0 * (-np.cos(angles)[:, None] * f[2] + np.sin(angles)[:, None] * f[0])
    model = LoadedHead(params, [0.0, 0.02], loads, cap=surface)
    assert not model.well_inside(0) and model.beyond_rim(0) is None and model.well_inside(1)

    def spring(*args):
        raise AssertionError("the holding spring was used")
    monkeypatch.setattr(model, "seat", spring)
    sweep = model.solve()
    assert list(sweep.failures) == [0] and sweep.failures[0].startswith("seated where the load points")
    assert "42 deg from the glenoid's axis, the rim at 45 deg there" in sweep.failures[0]
    assert [r["time_s"] for r in sweep.rows] == [0.02]
    assert sweep.rows[0]["contact_force_error"] < 1e-6
