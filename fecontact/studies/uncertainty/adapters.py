"""The one function a study needs of a model: a parameter mapping in, a sample's outputs
out. Adding a model to the uncertainty machinery is one adapter.

Every adapter has a ``name``, the ``base()`` mapping its paths refer to, ``build(mapping)``
(the validated parameters; raises InputError), ``evaluate(mapping)`` (a ``SampleOutput``),
the names of its ``scalars`` (the outputs analysed) and of its ``per_angle`` columns (stored
per angle; empty for a model without angles), and ``default_ranges`` (None where a ranges
file is required).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from ...core.parameter_mapping import from_mapping, to_mapping
from ...errors import InputError
from ...stability.formulations import CARTILAGE, Stability


@dataclass
class SampleOutput:
    """What one sample gives: per-angle columns, the scalar outputs, whether every requested
    angle converged, and why not.

    Parameters
    ----------
    per_angle : dict
        Column name -> array, all of equal length (one value per angle; empty for a model
        without angles).
    scalars : dict
        Output name -> float: the outputs the sensitivity analysis takes (NaN where there is
        no value, e.g. an angle that did not converge).
    converged : bool
        Whether every requested angle (or frame) converged.
    message : str
        Why not (empty when ``converged``).
    """

    per_angle: dict = field(default_factory=dict)
    scalars: dict = field(default_factory=dict)
    converged: bool = True
    message: str = ""


class Adapter(Protocol):
    """The contract of a model in an uncertainty study (see the module's docstring): a
    ``name``, the names of its ``scalars`` and ``per_angle`` columns, its
    ``default_ranges`` (a ranges mapping, or None where a ranges file is required), and the
    methods ``base``, ``build`` and ``evaluate``.

    Parameters
    ----------
    *args, **kwargs
        Unused: a protocol is a type to implement, not to instantiate.
    """

    name: str
    scalars: tuple[str, ...]
    per_angle: tuple[str, ...]
    default_ranges: dict | None

    def base(self) -> dict:
        """The base parameters, which the ranges' dotted paths refer to.

        Returns
        -------
        dict
            The nested parameter mapping (as ``fecontact config`` writes it).
        """
        ...

    def build(self, mapping: dict) -> object:
        """The validated parameters of a mapping.

        Parameters
        ----------
        mapping : dict
            A parameter mapping of the form of ``base()``.

        Returns
        -------
        object
            The model's parameters.

        Raises
        ------
        InputError
            For a value the model does not accept.
        """
        ...

    def evaluate(self, mapping: dict) -> SampleOutput:
        """Run the model on one sample's parameters.

        Parameters
        ----------
        mapping : dict
            A parameter mapping of the form of ``base()``.

        Returns
        -------
        SampleOutput
            The per-angle columns, the scalar outputs and whether the run converged.
        """
        ...


FE_SCALARS = ("max_translation_si_mm", "translation_si_30_mm", "translation_si_90_mm", "translation_si_150_mm",
              "peak_F_GH_N", "contact_angle_range_deg", "peak_pressure_MPa", "unsolved_angles")
BS_SCALARS = ("peak_F_GH_N", "peak_F_MD_N", "contact_angle_range_deg", "unsolved_angles")


class Shoulder2D:
    """The 2D models (``'ac'``, ``'bs'``, ``'algebraic'``) over ``angles`` (deg), from the
    parameters of ``params`` and ``fe`` (mm, N, MPa).

    Parameters
    ----------
    model : {'ac', 'bs', 'algebraic'}
        The 2D model (``studies.sweep.run_sweep``).
    angles : array_like
        The arm's abduction angles (degrees).
    params : ShoulderParameters, optional
        The base 2D parameters (default: Terrier et al. 2008's, Table A1).
    fe : FEParameters, optional
        The base finite-element settings (default: the defaults); their paths are under
        ``fe.``.
    """

    default_ranges = None

    def __init__(self, model: str, angles, params=None, fe=None):
        from ...shoulder2d.fe_parameters import FEParameters
        from ...shoulder2d.parameters import ShoulderParameters

        self.name, self.angles = model, np.asarray(angles, dtype=float)
        self._base = to_mapping(params or ShoulderParameters()) | {"fe": to_mapping(fe or FEParameters())}
        self.scalars = FE_SCALARS if model == "ac" else BS_SCALARS
        self.per_angle = (("translation_si_mm", "F_GH_N", "F_MD_N", "contact_angle_deg", "max_pressure_MPa")
                          if model == "ac" else ("F_GH_N", "F_MD_N", "contact_angle_deg"))

    def base(self) -> dict:
        """The base parameters: the 2D parameters' mapping, the finite-element settings under
        ``fe``.

        Returns
        -------
        dict
            The nested parameter mapping.
        """
        return self._base

    def build(self, mapping: dict):
        """The validated 2D parameters and finite-element settings of a mapping.

        Parameters
        ----------
        mapping : dict
            A parameter mapping of the form of ``base()``.

        Returns
        -------
        tuple of (ShoulderParameters, FEParameters)
            The parameters and the settings (checked against the machine's memory).

        Raises
        ------
        InputError
            For a value the models do not accept.
        """
        from ...shoulder2d.fe_parameters import FEParameters
        from ...shoulder2d.parameters import ShoulderParameters

        fe = from_mapping(mapping["fe"], FEParameters(), "fe.")
        fe.check_machine()
        return from_mapping(mapping, ShoulderParameters(), skip=("fe",)), fe

    def evaluate(self, mapping: dict) -> SampleOutput:
        """Sweep the model over the angles with one sample's parameters.

        Parameters
        ----------
        mapping : dict
            A parameter mapping of the form of ``base()``.

        Returns
        -------
        SampleOutput
            Per angle ``alpha_deg``, ``converged`` and the ``per_angle`` columns (mm, N,
            degrees, MPa); the scalars over the converged angles: peak forces (N), the
            contact angle's range (degrees), the unsolved angles' count and, for ``'ac'``,
            the superior-inferior translation (mm; peak and at 30, 90 and 150 degrees, NaN
            where not requested or not converged) and the peak pressure (MPa).
        """
        from ..sweep import run_sweep

        params, fe = self.build(mapping)
        res = run_sweep(self.name, params, self.angles, fe)
        t = res.table()
        ok = np.asarray(t["converged"], dtype=float) > 0 if "converged" in t else np.ones(len(self.angles), bool)
        per = {"alpha_deg": self.angles, "converged": ok.astype(np.int8),
               **{c: np.asarray(t[c], dtype=float) for c in self.per_angle}}
        return SampleOutput(per, self._scalars(per, ok), bool(ok.all()), "" if ok.all() else str(res.message))

    def _scalars(self, per: dict, ok) -> dict:
        def peak(c):
            v = per[c][ok]
            return float(np.max(v)) if v.size else math.nan

        beta = per["contact_angle_deg"][ok]
        out = {"peak_F_GH_N": peak("F_GH_N"), "unsolved_angles": float((~ok).sum()),
               "contact_angle_range_deg": float(np.ptp(beta)) if beta.size else math.nan}
        if self.name != "ac":
            out["peak_F_MD_N"] = peak("F_MD_N")
            return out
        out.update(max_translation_si_mm=peak("translation_si_mm"), peak_pressure_MPa=peak("max_pressure_MPa"))
        for a in (30, 90, 150):
            at = np.nonzero(np.isclose(self.angles, a) & ok)[0]
            out[f"translation_si_{a}_mm"] = float(per["translation_si_mm"][at[0]]) if at.size else math.nan
        return out


class Ishigami:
    """The Ishigami function y = sin x1 + a sin^2 x2 + b x3^4 sin x1 (a = 7, b = 0.1), the
    standard check of Sobol indices; its analytical indices are in ``ISHIGAMI_INDICES``."""

    name = "ishigami"
    scalars = ("y",)
    per_angle: tuple[str, ...] = ()
    default_ranges = {f"x{k}": [-math.pi, math.pi] for k in (1, 2, 3)}

    def base(self) -> dict:
        """The base point, the origin.

        Returns
        -------
        dict
            ``{"x1": 0.0, "x2": 0.0, "x3": 0.0}``.
        """
        return {"x1": 0.0, "x2": 0.0, "x3": 0.0}

    def build(self, mapping: dict):
        """The mapping itself (the function accepts every real input).

        Parameters
        ----------
        mapping : dict
            ``x1``, ``x2``, ``x3``.

        Returns
        -------
        dict
            ``mapping``.
        """
        return mapping

    def evaluate(self, mapping: dict) -> SampleOutput:
        """The function's value at one sample.

        Parameters
        ----------
        mapping : dict
            ``x1``, ``x2``, ``x3`` (radians; the default ranges are [-pi, pi]).

        Returns
        -------
        SampleOutput
            The scalar ``y``; no per-angle columns.
        """
        x1, x2, x3 = (float(mapping[k]) for k in ("x1", "x2", "x3"))
        y = math.sin(x1) + 7.0 * math.sin(x2) ** 2 + 0.1 * x3**4 * math.sin(x1)
        return SampleOutput({}, {"y": y})


ISHIGAMI_INDICES = {"S1": (0.3139, 0.4424, 0.0), "ST": (0.5576, 0.4424, 0.2437)}
"""Analytical first and total Sobol indices of the Ishigami function, a = 7, b = 0.1."""


class StabilityRecruitment:
    """A stability formulation on an Orthoload S8R task (the 3D model, SI units inside)
    against the in vivo force: paths ``stability.u`` (penalty weight) and
    ``stability.scale`` (perimeter scale); outputs the RMSE and peak against in vivo.

    Parameters
    ----------
    formulation : str
        One of ``stability.registry.FORMULATIONS`` (default ``"circle"``).
    task : str
        One of ``shoulder3d.orthoload.TASKS`` (default ``"lateral"``).
    every : int
        Keep every ``every``-th frame of the task's motion (default 4).

    Raises
    ------
    InputError
        For an unknown formulation or task.
    """

    scalars = ("rmse_BW_pct", "peak_BW_pct", "direction_rmse", "solved_fraction")
    per_angle: tuple[str, ...] = ()
    default_ranges = None

    def __init__(self, formulation: str = "circle", task: str = "lateral", every: int = 4):
        from ...shoulder3d.orthoload import TASKS
        from ...stability.registry import FORMULATIONS

        if formulation not in FORMULATIONS:
            raise InputError("formulation", f"{formulation!r} is not one of {', '.join(FORMULATIONS)}")
        if task not in TASKS:
            raise InputError("task", f"{task!r} is not one of {', '.join(TASKS)}")
        self.name, self.task, self.every = f"stability-{formulation}", task, every
        self._base = {"stability": to_mapping(Stability(formulation))}

    def base(self) -> dict:
        """The base parameters: the formulation's ``Stability`` settings under ``stability``.

        Returns
        -------
        dict
            The nested parameter mapping.
        """
        return self._base

    def build(self, mapping: dict):
        """The validated stability settings of a mapping.

        Parameters
        ----------
        mapping : dict
            A parameter mapping of the form of ``base()``.

        Returns
        -------
        Stability
            The formulation's settings.

        Raises
        ------
        InputError
            For a value the formulation does not accept.
        """
        return from_mapping(mapping["stability"], Stability(), "stability.")

    def evaluate(self, mapping: dict) -> SampleOutput:
        """Recruit the task's frames with one sample's stability settings and compare with
        the in vivo force (``studies.stability_study.compare``).

        Parameters
        ----------
        mapping : dict
            A parameter mapping of the form of ``base()``.

        Returns
        -------
        SampleOutput
            The scalars ``rmse_BW_pct`` and ``peak_BW_pct`` (percent body weight),
            ``direction_rmse`` and ``solved_fraction``; converged when every frame is solved.
        """
        from ...shoulder3d.orthoload import measured, subject_parameters, task_motion
        from ..stability3d import run_stability_3d
        from ..stability_study import compare

        stability = self.build(mapping)
        p, motion = subject_parameters(), task_motion(self.task, self.every)
        table = run_stability_3d(p, motion, stability).table()
        row = compare(table, measured(self.task, motion.t), stability, p.body_weight_N)
        return solved_sample(row, {"rmse_BW_pct": row["rmse_BW_pct"], "peak_BW_pct": row["peak_BW_pct"],
                                   "direction_rmse": row["direction_rmse"]})


def solved_sample(row: dict, scalars: dict, extra: dict | None = None) -> SampleOutput:
    """A recruitment sample's output: its scalars and the fraction of its frames solved.

    Parameters
    ----------
    row : dict
        The run's summary (``solved`` and ``frames``).
    scalars : dict
        The sample's scalars, before ``solved_fraction``.
    extra : dict, optional
        More scalars, after it.

    Returns
    -------
    SampleOutput
        ``scalars``, ``solved_fraction`` and ``extra``; converged when every frame is solved,
        else saying how many are not.
    """
    solved = row["solved"] / max(row["frames"], 1)
    return SampleOutput({}, {**scalars, "solved_fraction": solved, **(extra or {})}, solved == 1.0,
                        "" if solved == 1.0 else f"{row['frames'] - row['solved']} frames unsolved")


def against_in_vivo(row: dict, extra: dict | None = None) -> SampleOutput:
    """A thoracoscapular sample's output from its agreement with the in vivo force.

    Parameters
    ----------
    row : dict
        ``studies.osim_stability.in_vivo``'s entries.
    extra : dict, optional
        More scalars (the cap's).

    Returns
    -------
    SampleOutput
        ``rmse_BW_pct``, ``peak_BW_pct``, ``direction_error_deg``, ``solved_fraction`` and
        ``extra``; converged when every frame is solved.
    """
    return solved_sample(row, {"rmse_BW_pct": row["rmse_BW_pct"], "peak_BW_pct": row["peak_BW_pct"],
                               "direction_error_deg": row["direction_error_deg"]}, extra)


class ThoracoscapularStability(StabilityRecruitment):
    """A stability formulation on the OpenSim thoracoscapular model (SI units inside), solved
    from the task's maps (``fecontact.osim.linear_maps``; the adapter carries them to the
    workers, so OpenSim is needed only where the maps are built), against the in vivo force:
    the same paths and outputs as ``StabilityRecruitment``, the direction as an angle.

    Parameters
    ----------
    maps : MotionMaps
        The task's linear maps (``fecontact.osim.linear_maps.build_maps``).
    formulation : str
        One of ``stability.registry.FORMULATIONS`` (default ``"circle"``).
    task : str
        One of ``shoulder3d.orthoload.TASKS`` (default ``"lateral"``).

    Raises
    ------
    InputError
        For an unknown formulation or task.
    """

    scalars = ("rmse_BW_pct", "peak_BW_pct", "direction_error_deg", "solved_fraction")

    def __init__(self, maps, formulation: str = "circle", task: str = "lateral"):
        super().__init__(formulation, task)
        self.name, self.maps = f"thoracoscapular-{formulation}", maps

    def evaluate(self, mapping: dict) -> SampleOutput:
        """Recruit the maps' frames with one sample's stability settings and compare with the
        in vivo force (``studies.osim_stability.in_vivo``).

        Parameters
        ----------
        mapping : dict
            A parameter mapping of the form of ``base()``.

        Returns
        -------
        SampleOutput
            The scalars ``rmse_BW_pct`` and ``peak_BW_pct`` (percent body weight),
            ``direction_error_deg`` (degrees) and ``solved_fraction``; converged when every
            frame is solved.
        """
        from ...osim.tasks import RESERVE_RULE
        from ...shoulder3d.orthoload import BODY_WEIGHT_N, measured
        from ..osim_recruit import recruit
        from ..osim_stability import in_vivo, solve_path, thoracoscapular_stability

        st = thoracoscapular_stability(self.build(mapping))
        table = recruit(self.maps, st, BODY_WEIGHT_N, RESERVE_RULE, path=solve_path(st)).table()
        return against_in_vivo(in_vivo(table, measured(self.task, self.maps.t), BODY_WEIGHT_N))


class ThoracoscapularCartilage:
    """The cartilage as the stability formulation (the two-way coupling,
    ``studies.osim_contact_two_way``) on the thoracoscapular model, from the task's maps,
    every ``every``-th frame: paths ``cartilage.thickness_mm``, ``cartilage.c10_MPa`` (the
    bulk modulus scaled with it, the Poisson ratio kept), ``cartilage.head_radius_mm`` and
    ``cartilage.mismatch_mm`` (the glenoid's radius of curvature, the articular face's, minus
    the head's) and the weight ``cartilage.u`` on the translation (per mm^2); outputs the RMSE against the in
    vivo force and what the cap says of the raise. Units: mm and MPa in the cap, SI in the
    maps.

    Parameters
    ----------
    maps : MotionMaps
        The task's linear maps.
    task : str
        One of ``shoulder3d.orthoload.TASKS`` (default ``"lateral"``).
    head_radius_mm : float
        The subject's head radius (mm), the base value (``osim.glenoid.head_radius_mm``).
    every : int
        Keep every ``every``-th frame of the maps (default ``CARTILAGE_EVERY``).
    """

    scalars = ("rmse_BW_pct", "peak_BW_pct", "direction_error_deg", "solved_fraction", "translation_si_range_mm",
               "translation_ap_range_mm", "translation_max_mm", "peak_pressure_MPa")
    per_angle: tuple[str, ...] = ()
    default_ranges = {"cartilage.thickness_mm": [1.5, 3.0], "cartilage.c10_MPa": [0.9, 3.6],
                      "cartilage.head_radius_mm": [22.0, 27.0], "cartilage.mismatch_mm": [0.5, 4.0]}
    """Cartilage 1.5 to 3 mm thick, c10 half to twice the 3D model's, the head radii of
    adults, and a glenoid radius of curvature 0.5 to 4 mm beyond the head's (2 mm in the
    base)."""

    def __init__(self, maps, task: str = "lateral", head_radius_mm: float = 24.578, every: int = 0):
        from ...contact3d.parameters import Contact3DParameters

        every = every or CARTILAGE_EVERY
        self.name, self.task, self.maps = "thoracoscapular-contact", task, maps.subset(np.arange(0, maps.frames, every))
        base = Contact3DParameters()
        mismatch = base.cap.articular_radius_mm - base.cap.head_radius_mm
        self._base = {"cartilage": {"thickness_mm": base.cap.thickness_mm, "c10_MPa": base.c10_MPa,
                                    "head_radius_mm": float(head_radius_mm), "mismatch_mm": mismatch, "u": 0.0}}

    def base(self) -> dict:
        """The base parameters: the cap of the subject's head, under ``cartilage``.

        Returns
        -------
        dict
            The nested parameter mapping.
        """
        return self._base

    def build(self, mapping: dict):
        """The cap's parameters and the weight of a mapping.

        Parameters
        ----------
        mapping : dict
            A parameter mapping of the form of ``base()``.

        Returns
        -------
        params : Contact3DParameters
            The cap (meshed at the two-way coupling's size), its material.
        head_radius_mm : float
            The head's radius (mm).
        u : float
            The weight on the translation (per mm^2).

        Raises
        ------
        InputError
            For a value the cap does not accept (a glenoid no wider than the head).
        """
        from dataclasses import replace

        from ...core import checks
        from ..osim_contact_two_way import two_way_cap

        c = mapping["cartilage"]
        head = checks.number("cartilage.head_radius_mm", c["head_radius_mm"], low=10.0, high=40.0)
        glenoid = head + checks.number("cartilage.mismatch_mm", c["mismatch_mm"], low=0.0, low_open=True, high=20.0)
        c10 = checks.number("cartilage.c10_MPa", c["c10_MPa"], low=0.0, low_open=True, high=1e3)
        u = checks.number("cartilage.u", c["u"], low=0.0, high=1e6)
        base = two_way_cap()
        cap = replace(base.cap, head_radius_mm=head, articular_radius_mm=glenoid,
                      bone_radius_mm=glenoid + base.cap.bone_radius_mm - base.cap.articular_radius_mm,
                      thickness_mm=c["thickness_mm"])
        params = replace(base, cap=cap, c10_MPa=c10, bulk_modulus_MPa=base.bulk_modulus_MPa * c10 / base.c10_MPa)
        return params, head, u

    def evaluate(self, mapping: dict) -> SampleOutput:
        """Recruit the frames with the sample's cap as the formulation (two-way) and compare
        with the in vivo force.

        Parameters
        ----------
        mapping : dict
            A parameter mapping of the form of ``base()``.

        Returns
        -------
        SampleOutput
            The scalars: ``rmse_BW_pct``, ``peak_BW_pct``, ``direction_error_deg`` and
            ``solved_fraction`` as ``ThoracoscapularStability``'s, and the cap's
            ``translation_si_range_mm``, ``translation_ap_range_mm``, ``translation_max_mm``
            and ``peak_pressure_MPa``; converged when every frame is solved.
        """
        from ...osim.tasks import RESERVE_RULE
        from ...shoulder3d.orthoload import BODY_WEIGHT_N, measured
        from ..osim_contact_two_way import CouplingSettings, recruit_with_cartilage
        from ..osim_stability import cartilage_row, in_vivo

        params, head, u = self.build(mapping)
        res = recruit_with_cartilage(self.maps, Stability("none"), BODY_WEIGHT_N, head, RESERVE_RULE, params,
                                     CouplingSettings(u=u))
        table = res.table()
        cap = cartilage_row(table, res.parts["cartilage"])
        return against_in_vivo(in_vivo(table, measured(self.task, self.maps.t), BODY_WEIGHT_N),
                               {k: float(cap[k]) for k in self.scalars[4:]})


CARTILAGE_EVERY = 4
"""The cartilage adapter's default frame step: a sample of the lateral raise solves 51 of its
201 frames (about a minute on one core)."""
MODELS = ("ac", "bs", "algebraic", "ishigami", "stability", "thoracoscapular")
MODELS_2D = ("ac", "bs", "algebraic")
"""The models swept over the abduction angles (--from, --to, --step) with the 2D parameters."""


def adapter(model: str, angles=None, params=None, fe=None, formulation: str = "circle", task: str = "lateral",
            maps=None):
    """The adapter of ``model`` (one of ``MODELS``; ``thoracoscapular`` needs the task's ``maps``).

    Parameters
    ----------
    model : str
        One of ``MODELS``.
    angles : array_like, optional
        The abduction angles (degrees) of the 2D models.
    params : ShoulderParameters, optional
        The base 2D parameters.
    fe : FEParameters, optional
        The base finite-element settings of the 2D models.
    formulation : str
        The stability formulation of ``'stability'`` and ``'thoracoscapular'``.
    task : str
        The Orthoload task of ``'stability'`` and ``'thoracoscapular'``.
    maps : MotionMaps, optional
        The task's linear maps (``fecontact.osim.linear_maps.build_maps``), required by
        ``'thoracoscapular'``.

    Returns
    -------
    Adapter
        ``Shoulder2D``, ``Ishigami``, ``StabilityRecruitment``, ``ThoracoscapularStability``
        or, for the formulation ``contact``, ``ThoracoscapularCartilage``.

    Raises
    ------
    InputError
        For an unknown model.
    ValueError
        For ``'thoracoscapular'`` without ``maps``.
    """
    if model in MODELS_2D:
        return Shoulder2D(model, angles, params, fe)
    if model == "ishigami":
        return Ishigami()
    if model == "stability":
        return StabilityRecruitment(formulation, task)
    if model == "thoracoscapular":
        if maps is None:
            raise ValueError("the thoracoscapular adapter needs the task's maps")
        if formulation == CARTILAGE:
            from ...osim.glenoid import head_radius_mm
            from ...osim.tasks import model_path

            return ThoracoscapularCartilage(maps, task, head_radius_mm(model_path(task)))
        return ThoracoscapularStability(maps, formulation, task)
    raise InputError("model", f"{model!r} is not one of {', '.join(MODELS)}")
