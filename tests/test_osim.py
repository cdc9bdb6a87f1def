"""Recruitment on the OpenSim thoracoscapular model against the published per-frame solutions
of Hasan et al. 2025 and their in vivo RMSE, the OpenSim maps against OpenSim itself, the
cache, and the command line's one-line errors."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest

from fecontact.cli.main import main
from fecontact.io.files import read_table
from fecontact.io.maps_cache import cache_file, cached_maps
from fecontact.osim.glenoid import glenoid_axes
from fecontact.osim.recruitment import activation_bounds, reachable_equality, reserve_weights
from fecontact.osim.tasks import (
    PUBLISHED_RMSE_BW_PCT,
    RESERVE_RULE,
    TASKS,
    model_path,
    motion_path,
    published,
    variant_key,
)
from fecontact.shoulder3d.orthoload import BODY_WEIGHT_N, measured
from fecontact.stability.formulations import Stability
from fecontact.studies.osim_recruit import recruit
from fecontact.studies.osim_stability import agreement, in_vivo, solve_path, thoracoscapular_stability

osim = pytest.importorskip("opensim", reason="the opensim extra is not installed")

from fecontact.osim.linear_maps import build_maps  # noqa: E402  (needs opensim)

# the maps of the three tasks and their cache: the session's (conftest.py)


def _run(maps, name, **kw):
    st = thoracoscapular_stability(Stability(name, **kw))
    return st, recruit(maps, st, BODY_WEIGHT_N, RESERVE_RULE, path=solve_path(st)).table()


# ------------------------------------------------------------------ the maps against OpenSim

@pytest.mark.slow
def test_rebuilt_frames_match_the_cache_and_both_routes_agree(maps):
    """A few frames rebuilt with OpenSim, by the unit-path route and by the published route
    (one actuation override per unknown), against the cached maps."""
    frames = [0, 77, 200]
    for method in ("unit-paths", "overrides"):
        m = build_maps(model_path("lateral"), motion_path("lateral"), method=method, frames=frames)
        ref = maps["lateral"].subset(frames)
        for name in ("acceleration", "acceleration0", "reaction", "reaction0", "markers", "active", "passive"):
            a, b = getattr(m, name), getattr(ref, name)
            assert np.abs(a - b).max() <= 1e-9 * max(np.abs(b).max(), 1.0), (method, name)


@pytest.mark.slow
def test_maps_predict_a_direct_realisation(maps):
    """Accelerations and reaction of random activations and reserves, realised directly in
    OpenSim (every muscle at a AF + PF at once), against A x + b and G x + g."""
    from fecontact.osim.linear_maps import _Realizer
    from fecontact.osim.model import layout, load_model

    m = maps["anterior"]
    model = load_model(model_path("anterior"))
    rz = _Realizer(model, layout(model), "overrides")
    rng = np.random.default_rng(3)
    for k in (10, 120):
        rz.set_state(m.t[k], m.q[k], m.qdot[k])
        x = np.concatenate([rng.uniform(0, 1, m.n_muscles), rng.normal(0, 2, len(m.reserves))])
        for i, mus in enumerate(rz.muscles):
            mus.setOverrideActuation(rz.state, float(x[i] * m.active[k, i] + m.passive[k, i]))
        for j, r in enumerate(rz.reserves):
            rz._control(r, x[m.n_muscles + j])
        acc, force = rz.response()
        assert acc == pytest.approx(m.acceleration[k] @ x + m.acceleration0[k], rel=1e-9, abs=1e-9)
        assert force == pytest.approx(m.reaction[k] @ x + m.reaction0[k], rel=1e-9, abs=1e-7)


@pytest.mark.slow
def test_closed_chain_rank_and_projection(maps):
    """The acceleration map has rank 11 (lateral), 13 (anterior), 14 (posterior) of 17; the
    projected target is the least-squares one (its residual is orthogonal to the range)."""
    for task, rank in (("lateral", 11), ("anterior", 13), ("posterior", 14)):
        m = maps[task]
        A, b, q = m.acceleration[50], m.acceleration0[50], m.qddot[50]
        W, Q, r = reachable_equality(A, b, q)
        assert r == rank
        x = np.linalg.lstsq(W, Q, rcond=None)[0]
        residual = A @ x + b - q
        assert np.abs(A.T @ residual).max() <= 1e-8 * np.abs(A).max() * np.abs(residual).max()
        assert np.linalg.norm(residual) == pytest.approx(np.linalg.norm(A @ np.linalg.lstsq(A, q - b, rcond=None)[0]
                                                                        + b - q), rel=1e-8)


@pytest.mark.parametrize("scale", [1e-3, 1.0, 1e3])
def test_the_closed_chain_rank_does_not_change_with_the_units(scale):
    """Singular values 1, 0.3, 1e-7 (reachable) and 1e-11 (not, below RANK_RTOL = 1e-9 of
    the largest): rank 3 whether A, b and qddot are in these units or scaled by 1e+-3, and
    the same projected solution."""
    rng = np.random.default_rng(4)
    U, _ = np.linalg.qr(rng.normal(size=(6, 4)))
    V, _ = np.linalg.qr(rng.normal(size=(9, 4)))
    A = U @ np.diag([1.0, 0.3, 1e-7, 1e-11]) @ V.T
    b, q = rng.normal(size=6), rng.normal(size=6)
    W, Q, r = reachable_equality(scale * A, scale * b, scale * q)
    W1, Q1, r1 = reachable_equality(A, b, q)
    assert r == r1 == 3
    assert np.linalg.lstsq(W, Q, rcond=None)[0] == pytest.approx(np.linalg.lstsq(W1, Q1, rcond=None)[0], rel=1e-6)


@pytest.mark.slow
def test_glenoid_frame_is_orthonormal_and_anatomical(maps):
    ax = glenoid_axes(maps["lateral"].markers)
    assert np.einsum("nij,nkj->nik", ax, ax) == pytest.approx(np.broadcast_to(np.eye(3), ax.shape), abs=1e-12)
    # on a right shoulder superior x anterior points medially, against the outward normal
    assert np.linalg.det(ax) == pytest.approx(-np.ones(len(ax)))
    # arm at the side (frame 0): superior is up, anterior is forward, the normal faces out laterally
    assert ax[0, 0] @ [0, 1, 0] > 0.95 and ax[0, 1] @ [1, 0, 0] > 0.6 and ax[0, 2] @ [0, 0, 1] > 0.5


# ------------------------------------------------------------------ the problem's pieces

def test_activation_bounds_of_belli_2023():
    a = np.array([0.0, 0.2, 0.5, 1.0])
    lb, ub = activation_bounds(a, 0.02)
    # dt / t_deact = 0.5 and dt / t_act = 2: lb = a - a (0.5 + 1.5 a) / 2, ub = 1
    assert lb == pytest.approx(a - a * (0.5 + 1.5 * a) / 2) and ub == pytest.approx(np.ones(4))
    lb, ub = activation_bounds(a, 0.002)
    assert ub == pytest.approx(np.minimum(a + (1 - a) * 0.2 / (0.5 + 1.5 * a), 1))


@pytest.mark.slow
def test_reserve_weight_rules(maps):
    m = maps["lateral"]
    by_joint = dict(zip(m.reserves, reserve_weights(m, 10.0, "joint")))
    assert by_joint["shoulder_elv_actuator"] == by_joint["scapula_winging_actuator"] == 10.0
    assert by_joint["clav_prot_actuator"] == by_joint["elbow_actuator"] == 1.0
    by_position = dict(zip(m.reserves, reserve_weights(m, 10.0, "position")))
    # the published solver's indexing: the 9th to 15th actuators take the weight
    assert by_position["clav_prot_actuator"] == 10.0 and by_position["shoulder_elv_actuator"] == 1.0
    assert sum(by_position.values()) == sum(by_joint.values())


# ------------------------------------------------------------------ against the published solutions

@pytest.mark.slow
@pytest.mark.parametrize("task", list(TASKS))
@pytest.mark.parametrize("name", ["none", "circle"])
def test_agrees_with_the_published_solutions(maps, task, name):
    """Per frame: GH force magnitude within 0.5 % (median) and 3 % (largest), direction
    within 1 degree, and the objective no higher than the published one (median)."""
    st, table = _run(maps[task], name)
    assert table["success"].all()
    a = agreement(table, maps[task], st, published(name, task))
    assert a["agree_median_pct"] <= 0.5 and a["agree_max_pct"] <= 3.0 and a["agree_direction_max_deg"] <= 1.0
    assert a["objective_ratio_median"] <= 1.0 + 1e-4


@pytest.mark.slow
@pytest.mark.parametrize("task", list(TASKS))
def test_other_formulations_agree_as_closely(maps, task):
    for name, kw in (("ellipse", {}), ("polynomial", {}), ("planar", {}), ("curve", {}), ("planar", {"u": 1.0}),
                     ("curve", {"u": 1.0}), ("polynomial", {"scale": 2.0})):
        st, table = _run(maps[task], name, **kw)
        a = agreement(table, maps[task], st, published(variant_key(name, st.u, st.scale), task))
        assert a["agree_median_pct"] <= 0.5 and a["agree_max_pct"] <= 3.0, (name, kw, a)
        assert a["agree_direction_max_deg"] <= 1.0, (name, kw, a)


@pytest.mark.slow
def test_point_and_conditional_are_feasible_and_no_costlier(maps):
    """The published Point solutions leave the glenoid axis, the published Conditional ones
    stop at costlier points: fecontact's are on the axis, and cost less, frame by frame."""
    m = maps["lateral"]
    st, table = _run(m, "point")
    a = agreement(table, m, st, published("point", "lateral"))
    assert np.nanmax(table["r_sc"]) <= 1e-6 and a["published_infeasible_frames"] == m.frames
    st, table = _run(m, "conditional")
    pub = published("conditional", "lateral")
    from fecontact.studies.osim_stability import objective_of

    w = np.concatenate([np.ones(m.n_muscles), reserve_weights(m, 10.0, RESERVE_RULE)])
    ratio = table["objective"] / objective_of(m, st, w, np.column_stack([pub.activations, pub.reserves]))
    assert np.all(ratio <= 1 + 1e-4) and np.median(ratio) < 0.95


@pytest.mark.slow
def test_planar_sqp_reaches_the_global_scan(maps):
    m = maps["anterior"].subset(np.arange(60, 90))
    st = Stability("planar")
    scan = recruit(m, st, BODY_WEIGHT_N, RESERVE_RULE, path="convex").table()
    sqp = recruit(m, st, BODY_WEIGHT_N, RESERVE_RULE, path="nonlinear").table()
    assert sqp["objective"] == pytest.approx(scan["objective"], rel=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize("task", list(TASKS))
def test_in_vivo_rmse_of_the_paper(maps, task):
    """Magnitude RMSE against the in vivo force within 0.5 %BW of Hasan et al. 2025's, for
    None, Circle, Ellipse, Polynomial, Planar and Curve."""
    meas = measured(task, maps[task].t)
    for name in ("none", "circle", "ellipse", "polynomial", "planar", "curve"):
        _, table = _run(maps[task], name)
        rmse = in_vivo(table, meas, BODY_WEIGHT_N)["rmse_BW_pct"]
        assert rmse == pytest.approx(PUBLISHED_RMSE_BW_PCT[task][name], abs=0.5), name


# ------------------------------------------------------------------ the cache

@pytest.mark.slow
def test_cache_reuses_and_rebuilds(maps, cache_dir, tmp_path):
    built = []

    def build():
        built.append(1)
        return maps["posterior"]
    again, path, seconds = cached_maps(model_path("posterior"), motion_path("posterior"), build, cache_dir)
    assert seconds is None and not built and path.is_file()
    assert np.array_equal(again.acceleration, maps["posterior"].acceleration)
    edited = tmp_path / "edited.mot"
    edited.write_text(motion_path("posterior").read_text() + "\n")
    assert cache_file(cache_dir, model_path("posterior"), edited, "unit-paths") != path
    path.write_bytes(b"truncated")                    # a broken cache file is rebuilt, not trusted
    cached_maps(model_path("posterior"), motion_path("posterior"), build, cache_dir)
    assert built == [1]


@pytest.mark.slow
def test_a_cache_that_cannot_be_written_is_a_note(maps, tmp_path, capsys):
    blocked = tmp_path / "blocked"
    blocked.write_text("a file where the cache folder would be")
    notes = []
    got, _, seconds = cached_maps(model_path("posterior"), motion_path("posterior"), lambda: maps["posterior"],
                                  blocked, on_note=notes.append)
    assert got is maps["posterior"] and seconds is not None
    assert len(notes) == 1 and "not cached" in notes[0] and blocked.read_text().startswith("a file")


@pytest.mark.slow
def test_uncertainty_adapter_on_the_thoracoscapular_model(maps):
    """The penalty weight u of the planar penalty on the posterior raise: u = 3 is the
    paper's 59.1 %BW, and a larger u (a more central force) costs more co-contraction."""
    from fecontact.studies.uncertainty.adapters import adapter

    model = adapter("thoracoscapular", formulation="planar", task="posterior", maps=maps["posterior"])
    rmse = []
    for u in (1.0, 3.0, 10.0):
        out = model.evaluate({"stability": {"name": "planar", "u": u, "scale": 1.0}})
        assert out.converged and out.scalars["solved_fraction"] == 1.0
        rmse.append(out.scalars["rmse_BW_pct"])
    assert rmse[1] == pytest.approx(PUBLISHED_RMSE_BW_PCT["posterior"]["planar"], abs=0.5)
    assert rmse[0] < rmse[1] < rmse[2]


@pytest.mark.slow
def test_uncertainty_study_cli(maps, cache_dir, tmp_path, capsys):
    ranges = tmp_path / "r.toml"
    ranges.write_text('"stability.scale" = [0.5, 2.0]\n')
    out = tmp_path / "u"
    assert main(["study", "uncertainty", "--model", "thoracoscapular", "--formulation", "circle", "--task",
                 "posterior", "--ranges", str(ranges), "--method", "mc", "--samples", "4", "--workers", "1",
                 "--cache", str(cache_dir), "--out", str(out)]) == 0
    definition = json.loads((out / "study.json").read_text())
    assert definition["model"] == "thoracoscapular-circle" and definition["maps"].endswith(".npz")
    assert len(list((out / "samples").glob("*.parquet"))) == 4


# ------------------------------------------------------------------ the command line

@pytest.mark.slow
def test_recruit_writes_the_columns_and_figures(maps, cache_dir, tmp_path, capsys):
    out = tmp_path / "r"
    assert main(["recruit", "--model", "thoracoscapular", "--task", "lateral", "--stability", "circle",
                 "--cache", str(cache_dir), "--out", str(out)]) == 0
    t = read_table(out / "recruit.csv")
    for col in ("time_s", "F_GH_x_N", "F_GH_y_N", "F_GH_z_N", "F_GH_N", "F_GH_BW", "F_GH_compression_N",
                "F_GH_superior_N", "F_GH_anterior_N", "r_sc", "a_Supraspinatus_A", "reserve_shoulder_elv",
                "acc_residual", "solve_ms"):
        assert col in t, col
    assert len(t["time_s"]) == 201 and np.all(t["r_sc"] <= 0.5 + 1e-6)
    assert t["F_GH_BW"] == pytest.approx(t["F_GH_N"] / 830.0)
    meta = json.loads((out / "recruit.json").read_text())
    assert meta["maps_from_cache"] and meta["versions"]["opensim"] and meta["stability"] == "circle"
    for f in ("activations.png", "force_magnitude.png", "force_direction.png"):
        assert (out / f).stat().st_size > 10_000
    osim = pytest.importorskip("opensim")
    for name, prefix, suffix in (("activations", "a_", "/activation"), ("reserves", "reserve_", "")):
        sto = osim.TimeSeriesTable(str(out / f"{name}.sto"))       # what the OpenSim GUI reads back
        labels = list(sto.getColumnLabels())
        assert len(labels) == (33 if name == "activations" else 17) and sto.getNumRows() == 201
        assert np.allclose(np.array(sto.getIndependentColumn()), t["time_s"], atol=1e-9)
        first = labels[0]
        assert first.startswith("/forceset/") and first.endswith(suffix)
        values = sto.getDependentColumn(first).to_numpy()
        column = (prefix + first[len("/forceset/"):len(first) - len(suffix)] if name == "activations"
                  else next(k for k in t if k.startswith(prefix) and np.allclose(t[k], values, rtol=1e-9)))
        assert np.allclose(values, t[column], rtol=1e-9, atol=1e-12), (name, first, column)


@pytest.mark.slow
def test_recruit_contact_one_way_on_a_short_raise(cache_dir, tmp_path, capsys):
    """--contact on the first 16 frames of the posterior raise: every frame in contact, the
    columns, the figures, the fields and what recruit.json says of the cap."""
    out = tmp_path / "c"
    code = main(["recruit", "--model", "thoracoscapular", "--osim", str(model_path("posterior")), "--motion",
                 str(_motion(tmp_path, rows=16)), "--body-weight", "830", "--stability", "circle", "--contact",
                 "--fields", "--cache", str(cache_dir), "--out", str(out)])
    t = read_table(out / "recruit.csv")
    meta = json.loads((out / "recruit.json").read_text())["contact"]
    assert code == 0, meta["frames_without_contact"]
    assert np.all(t["contact_converged"] == 1.0) and not meta["frames_without_contact"]
    assert meta["head_radius_mm"] == pytest.approx(24.578322293452427) and meta["cap"]["height_mm"] == 39.0
    theta = np.arctan(np.hypot(t["F_GH_superior_N"], t["F_GH_anterior_N"]) / t["F_GH_compression_N"])
    rigid_rise = 2.0 * (1.0 - np.cos(theta))           # mm: the head riding up a rigid socket 2 mm wider
    assert np.all(t["translation_ml_mm"] < rigid_rise) and np.all(t["contact_area_mm2"] > 50)
    assert np.all(np.sign(t["translation_si_mm"]) == np.sign(t["F_GH_superior_N"]))
    assert (out / "centroid_path.png").stat().st_size > 10_000 and (out / "pressure.gif").stat().st_size > 10_000
    assert len(list((out / "fields").glob("cartilage_*.vtu"))) == 16 and (out / "fields.pvd").exists()


@pytest.mark.slow
def test_recruit_with_the_cartilage_two_way_on_a_short_raise(cache_dir, tmp_path, capsys):
    """--stability contact on the first 16 frames of the posterior raise: every frame solved
    with the joint force the cap's, the accelerations matched as every formulation matches
    them (the same residual as None's), the activation bounds chained, and the cap's
    columns, figures and fields."""
    motion = str(_motion(tmp_path, rows=16))
    common = ["recruit", "--model", "thoracoscapular", "--osim", str(model_path("posterior")), "--motion", motion,
              "--body-weight", "830", "--cache", str(cache_dir)]
    assert main([*common, "--stability", "none", "--out", str(tmp_path / "none")]) == 0
    code = main([*common, "--stability", "contact", "--fields", "--out", str(tmp_path / "two")])
    meta = json.loads((tmp_path / "two" / "recruit.json").read_text())
    assert code == 0, meta["contact"]["frames_without_contact"]
    t, none = read_table(tmp_path / "two" / "recruit.csv"), read_table(tmp_path / "none" / "recruit.csv")
    assert meta["stability"] == "contact" and meta["contact"]["coupling"] == "two-way" and meta["u"] == 0.0
    assert meta["force_gap_max"] <= 1e-6 and np.all(t["contact_converged"] == 1.0) and np.all(t["success"] == 1.0)
    assert np.allclose(t["acc_residual"], none["acc_residual"], rtol=1e-5, atol=1e-8)
    a = np.column_stack([t[k] for k in t if k.startswith("a_")])
    dt = float(np.median(np.diff(t["time_s"])))
    for k in range(1, len(a)):
        lower, upper = activation_bounds(a[k - 1], dt)
        assert np.all(a[k] >= lower - 1e-7) and np.all(a[k] <= upper + 1e-7)
    assert np.all(t["F_GH_compression_N"] > 0) and np.all(t["objective"] >= none["objective"] - 1e-9)
    assert (tmp_path / "two" / "centroid_path.png").stat().st_size > 10_000
    assert len(list((tmp_path / "two" / "fields").glob("cartilage_*.vtu"))) == 16
    assert "cartilage (two-way" in capsys.readouterr().out


@pytest.mark.slow
def test_frames_without_a_solution_are_exit_3_with_the_table(maps, cache_dir, tmp_path, capsys):
    """A weight of 1e300 on the reserves leaves no frame a solution: the table is written
    (every row unsolved, NaN) and the run ends with exit 3, not an internal error."""
    from fecontact.osim.tasks import model_path, motion_path

    out = tmp_path / "r"
    code = main(["recruit", "--model", "thoracoscapular", "--osim", str(model_path("lateral")), "--motion",
                 str(motion_path("lateral")), "--body-weight", "800", "--stability", "circle", "--reserve-weight",
                 "1e300", "--cache", str(cache_dir), "--out", str(out)])
    text = capsys.readouterr().out
    assert code == 3 and "201 frames without a solution" in text and "no frame solved" in text
    t = read_table(out / "recruit.csv")
    assert len(t["time_s"]) == 201 and not t["success"].any() and np.all(np.isnan(t["F_GH_N"]))


@pytest.mark.slow
def test_recruit_any_model_and_motion(cache_dir, tmp_path, capsys):
    out = tmp_path / "any"
    assert main(["recruit", "--model", "thoracoscapular", "--osim", str(model_path("posterior")), "--motion",
                 str(motion_path("posterior")), "--body-weight", "700", "--cache", str(cache_dir),
                 "--out", str(out)]) == 0
    meta = json.loads((out / "recruit.json").read_text())
    assert meta["reserve_rule"] == "joint" and meta["body_weight_N"] == 700.0


@pytest.mark.slow
def test_study_thoracoscapular(maps, cache_dir, tmp_path, capsys):
    out = tmp_path / "s"
    from fecontact.stability.registry import FORMULATIONS

    assert main(["study", "stability", "--model", "thoracoscapular", "--tasks", "posterior", "--no-sensitivity",
                 "--formulations", ",".join(FORMULATIONS), "--cache", str(cache_dir), "--out", str(out)]) == 0
    t = read_table(out / "stability_summary.csv")
    assert len(t["rmse_BW_pct"]) == 8 and (out / "figure3.png").exists()
    assert np.nanmax(np.abs(t["rmse_BW_pct"] - t["published_rmse_BW_pct"])) <= 0.5
    assert np.all(np.isnan(t["contact_frames"]))          # the eight are not seen by the cap


@pytest.mark.slow
def test_the_study_rows_of_the_cartilage(maps, tmp_path):
    """The study's cartilage rows on the first 16 frames of the posterior raise: two-way
    solves every frame with the cap's translations and pressure; one-way is None's force
    under the same cap, the frames it holds counted; neither has a published RMSE."""
    from fecontact.osim.glenoid import head_radius_mm
    from fecontact.studies.osim_stability import CARTILAGE_ROWS, run_osim_study

    short = maps["posterior"].subset(np.arange(16))
    res = run_osim_study(lambda task: short, lambda key, task: None, ("posterior",), False,
                         ("none", *CARTILAGE_ROWS), head_radius_of=lambda task: head_radius_mm(model_path(task)))
    rows = {r["formulation"]: r for r in res.parts["rows"]}
    assert list(rows) == ["none", "contact", "contact-one-way"]
    two, one = rows["contact"], rows["contact-one-way"]
    assert two["solved"] == 16 and two["contact_frames"] == 16 and np.isnan(two["published_rmse_BW_pct"])
    assert 0 < two["translation_max_mm"] < 6 and two["peak_pressure_MPa"] > 1 and two["max_contact_area_mm2"] > 50
    assert one["contact_frames"] == one["solved"] <= 16 and np.isnan(rows["none"]["contact_frames"])
    assert two["u"] == 0.0 and np.isnan(one["u"])                  # the coupling's weight, none one-way
    table = res.parts["tables"]["posterior"]["contact"]
    assert np.all(table["contact_converged"] == 1) and np.all(np.isfinite(table["translation_si_mm"]))


def _motion(tmp_path, rows=None, columns=None, nan=False):
    """A copy of the posterior raise, cut to ``rows`` frames, with other columns or a NaN."""
    text = motion_path("posterior").read_text().splitlines()
    k = next(i for i, line in enumerate(text) if line.strip().lower() == "endheader")
    header, names, data = text[:k + 1], text[k + 1].split(), text[k + 2:]
    if columns:
        names = [columns.get(n, n) for n in names]
    if rows is not None:
        data = data[:rows]
    if nan:
        cells = data[5].split()
        cells[3] = "NaN"
        data[5] = "\t".join(cells)
    path = tmp_path / "bad.mot"
    path.write_text("\n".join(header + ["\t".join(names)] + data) + "\n")
    return path


@pytest.mark.parametrize("case, field", [("one frame", "--motion"), ("nan", "--motion"), ("columns", "--motion"),
                                         ("osim", "--osim"), ("task", "--task"), ("no body weight", "--body-weight"),
                                         ("both", "--task"), ("negative body weight", "--body-weight"),
                                         ("no reserves", "--reserve-weight"), ("convex curve", "--path")])
def test_bad_input_is_one_line(tmp_path, capsys, case, field):
    argv = ["recruit", "--model", "thoracoscapular", "--cache", str(tmp_path / "cache"), "--out", str(tmp_path / "o")]
    osim_file = str(model_path("posterior"))
    if case == "one frame":
        argv += ["--osim", osim_file, "--motion", str(_motion(tmp_path, rows=1)), "--body-weight", "830"]
    elif case == "nan":
        argv += ["--osim", osim_file, "--motion", str(_motion(tmp_path, nan=True)), "--body-weight", "830"]
    elif case == "columns":
        argv += ["--osim", osim_file, "--motion", str(_motion(tmp_path, columns={"shoulder_elv": "elevation"})),
                 "--body-weight", "830"]
    elif case == "osim":
        broken = tmp_path / "broken.osim"
        broken.write_text("<OpenSimDocument><Model>not a model")
        argv += ["--osim", str(broken), "--motion", str(motion_path("posterior")), "--body-weight", "830"]
    elif case == "task":
        argv += ["--task", "sideways"]
    elif case == "no body weight":
        argv += ["--osim", osim_file, "--motion", str(motion_path("posterior"))]
    elif case == "negative body weight":
        argv += ["--task", "lateral", "--body-weight", "-80"]
    elif case == "no reserves":
        argv += ["--task", "lateral", "--reserve-weight", "none"]
    elif case == "convex curve":
        argv += ["--task", "lateral", "--stability", "curve", "--path", "convex"]
    else:
        argv += ["--task", "lateral", "--osim", osim_file]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert field in err and "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "o").exists()


def test_without_opensim_the_error_names_the_install(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "opensim", None)          # import opensim now raises ImportError
    assert main(["recruit", "--model", "thoracoscapular", "--task", "lateral", "--cache", str(tmp_path / "c"),
                 "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "pip install 'fecontact[opensim]'" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists() and not (tmp_path / "c").exists()


@pytest.mark.slow
def test_the_cartilage_adapter_varies_the_cap(cache_dir, tmp_path):
    """The uncertainty adapter of the two-way coupling on the first 16 frames of the
    posterior raise (every 4th): a glenoid no wider than the head refused, each sample's
    scalars finite, and a more conforming glenoid (1 mm beyond the head, not 4) holding the
    head nearer the middle."""
    from fecontact.errors import InputError
    from fecontact.studies.uncertainty.adapters import ThoracoscapularCartilage, adapter

    motion = _motion(tmp_path, rows=16)
    maps, _, _ = cached_maps(model_path("posterior"), motion, lambda: build_maps(model_path("posterior"), motion),
                             cache_dir)
    model = adapter("thoracoscapular", formulation="contact", task="posterior", maps=maps)
    assert isinstance(model, ThoracoscapularCartilage) and model.maps.frames == 4
    base = model.base()["cartilage"]
    assert base["head_radius_mm"] == pytest.approx(24.578322293452427)
    assert base["mismatch_mm"] == pytest.approx(2.0)
    with pytest.raises(InputError, match="mismatch_mm"):
        model.build({"cartilage": dict(base, mismatch_mm=0.0)})
    out = {}
    for extra in (1.0, 4.0):
        sample = model.evaluate({"cartilage": dict(base, mismatch_mm=extra)})
        assert sample.converged, sample.message
        assert all(np.isfinite(v) for v in sample.scalars.values()), sample.scalars
        out[extra] = sample.scalars
    assert out[1.0]["translation_max_mm"] < out[4.0]["translation_max_mm"]
