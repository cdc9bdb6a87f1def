"""The one vocabulary of every table and file: each column's name, unit and meaning,
defined once, and which columns each output holds, in which frame.

Names follow one rule: the quantity, then its unit (``F_GH_N``, ``alpha_deg``,
``translation_si_mm``); a dimensionless quantity has no unit suffix (``r_sc``,
``direction_si``). A template holds a placeholder in angle brackets (``F_<muscle>_N``,
``a_<muscle>``): a table has one column per value.

The joint force has one set of names in every family:

- ``F_GH_x_N``, ``F_GH_y_N``, ``F_GH_z_N``, ``F_GH_N``, ``F_GH_BW``: the glenohumeral force,
  its magnitude and its magnitude in body weights (a fraction: 0.8 is 80 %BW). It is the
  force of the glenoid on the humerus in the 2D and 3D shoulder models (Terrier et al. 2008
  and 2010), and the force on the scapula in OpenSim models, as Hasan et al. 2025 report it;
  each output states its frame;
- ``F_GH_compression_N``, ``F_GH_superior_N``, ``F_GH_anterior_N``: its split in the
  glenoid frame, always as the load the glenoid carries (the force of the humerus on the
  glenoid, Hasan et al. 2025): compression along the inward normal (> 0: the joint is
  compressed), shear along the glenoid's superior and anterior axes;
- ``direction_si``, ``direction_ap``: that shear over the compression (where the line of
  action meets the glenoid plane, per unit of head-to-glenoid distance), and ``r_sc`` its
  magnitude, |shear| / compression (Hasan et al. 2025 Eq. 6; inf where not compressed).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from .muscles import MUSCLES


@dataclass(frozen=True)
class Column:
    """One column: its ``name`` (or template), ``unit`` ('1' where dimensionless) and
    ``meaning`` (with its sign convention).

    Parameters
    ----------
    name : str
        The column's name, or a template with placeholders such as ``<muscle>``.
    unit : str
        Its unit ('1' where dimensionless).
    meaning : str
        What it holds, with its sign convention.
    """

    name: str
    unit: str
    meaning: str

    def pattern(self) -> re.Pattern:
        """The names the column stands for (a template's placeholder: any name).

        Returns
        -------
        re.Pattern
            Matches the concrete names of the column.
        """
        parts = re.split(r"<[a-z_]+>", self.name)
        return re.compile("^" + "[A-Za-z0-9_.#]+?".join(re.escape(p) for p in parts) + "$")


_COLUMNS = [
    # angles, times and poses
    Column("alpha_deg", "deg", "total (humerothoracic) abduction alpha = alpha_gh + alpha_st"),
    Column("alpha_gh_deg", "deg", "glenohumeral abduction (the humerus on the scapula)"),
    Column("alpha_st_deg", "deg", "scapulothoracic rotation (the scapula on the thorax; rhythm alpha_gh / alpha_st)"),
    Column("time_s", "s", "time of the frame"),
    Column("phi_deg", "deg", "plane of elevation (Terrier et al. 2010's Euler angles, ISB Y-X-Y)"),
    Column("theta_deg", "deg", "elevation (negative for abduction in Table 1 axes)"),
    Column("psi_deg", "deg", "axial rotation"),
    Column("Q_<angle>_Nm", "N m", "generalised force the muscles supply along the Euler angle phi, theta or psi"),
    # muscles
    Column("F_<muscle>_N", "N", "force of the muscle (MD, AD, PD, SS, SC, IS: middle, anterior, posterior deltoid, "
           "supraspinatus, subscapularis, infraspinatus with teres minor)"),
    Column("F_<muscle>_pct_Fmax", "%", "muscle force in percent of its strength Fmax = 40 N/cm^2 x PCSA"),
    Column("a_<muscle>", "1", "activation of an OpenSim model's muscle (0 to 1)"),
    Column("reserve_<coordinate>", "1", "control of the reserve actuator of an OpenSim coordinate (its force or "
           "moment over the actuator's optimal force)"),
    Column("reserve_norm_Nm", "N m", "magnitude of the reserve moments of a recruitment (0 where the muscles suffice)"),
    Column("rotator_cuff_share", "1", "(F_SS + F_SC + F_IS) / sum of the muscle forces"),
    Column("md_length_mm", "mm", "path length of the middle deltoid, origin to insertion (its shortening is the "
           "abduction's actuation)"),
    Column("md_wrap_deg", "deg", "arc of the middle deltoid on its wrap circle (0: straight)"),
    Column("ss_wrap_deg", "deg", "arc of the supraspinatus on its wrap circle (0: straight)"),
    Column("<muscle>_wrap_deg", "deg", "arc of the muscle (lower-case name) on its wrap sphere, 3D (0: straight)"),
    Column("md_wrapped_nodes", "1", "chain nodes of the middle deltoid in contact with its circle (chain cables)"),
    Column("ss_wrapped_nodes", "1", "chain nodes of the supraspinatus in contact with its circle (chain cables)"),
    # the joint force
    Column("F_GH_x_N", "N", "x component of the glenohumeral force F_GH (the output states the body and frame)"),
    Column("F_GH_y_N", "N", "y component of F_GH"),
    Column("F_GH_z_N", "N", "z component of F_GH"),
    Column("F_GH_N", "N", "magnitude of F_GH"),
    Column("F_GH_BW", "1", "magnitude of F_GH in body weights (a fraction: 0.8 is 80 %BW)"),
    Column("F_GH_compression_N", "N", "compression of the glenoid: the load it carries along its inward normal "
           "(> 0: compressed)"),
    Column("F_GH_superior_N", "N", "shear of the load the glenoid carries along its superior axis (> 0: towards the "
           "superior rim)"),
    Column("F_GH_anterior_N", "N", "shear of the load the glenoid carries along its anterior axis (> 0: towards the "
           "anterior rim)"),
    Column("direction_si", "1", "superior shear over compression: where the line of action meets the glenoid plane, "
           "per unit head-to-glenoid distance (> 0 superior)"),
    Column("direction_ap", "1", "anterior shear over compression (> 0 anterior)"),
    Column("r_sc", "1", "stability ratio |shear| / compression (Hasan et al. 2025 Eq. 6; inf where the joint is not "
           "compressed)"),
    Column("contact_angle_deg", "deg", "beta = atan2(-F_GH_y, F_GH_x): where the line of action meets the articular "
           "surfaces, seen from the head centre (> 0 superior; the rims at +-33 deg)"),
    Column("inside_<perimeter>", "1", "1 where the force's direction lies inside the published perimeter (circle, "
           "ellipse, polynomial; scale 1)"),
    # the head and the contact
    Column("head_x_mm", "mm", "humeral head centre along the output frame's x axis (lateral), from its position at "
           "rest"),
    Column("head_y_mm", "mm", "humeral head centre along the output frame's y axis (2D: superior; 3D: anterior), from "
           "its position at rest"),
    Column("head_z_mm", "mm", "humeral head centre along the 3D frame's Z axis (superior), from its position at rest"),
    Column("translation_si_mm", "mm", "superior-inferior position of the head centre relative to the glenoid cavity "
           "centre, along the glenoid's superior axis (> 0 superior; 0 a centred joint)"),
    Column("translation_ap_mm", "mm", "anterior-posterior position of the head centre relative to the glenoid cavity "
           "centre, along the glenoid's anterior axis (> 0 anterior)"),
    Column("translation_ml_mm", "mm", "medial-lateral position of the head centre along the glenoid's outward normal, "
           "from the concentric position (> 0 lateral, away from the glenoid; < 0 pressed into the cartilage)"),
    Column("contact_converged", "1", "1 where the glenoid cap carries the frame's joint force with the head in "
           "contact (one-way); 0: no contact solution (recruit.json says why), the contact columns NaN"),
    Column("max_pressure_MPa", "MPa", "peak contact pressure on the cartilage"),
    Column("contact_width_mm", "mm", "arc length of the loaded zone on the articular surface (Hertzian edges)"),
    Column("rim_contact", "1", "1 where the loaded zone reaches the superior rim (3D: the rim's superior half), -1 "
           "the inferior, 0 neither"),
    Column("contact_area_mm2", "mm^2", "area of the loaded zone of the articular face (the tributary areas of the "
           "loaded nodes: the zone to within half an element)"),
    Column("centroid_si_mm", "mm", "pressure-weighted centroid of the contact, from the glenoid centre along the "
           "glenoid's superior axis (> 0 superior)"),
    Column("centroid_ap_mm", "mm", "pressure-weighted centroid of the contact, from the glenoid centre along the "
           "glenoid's anterior axis (> 0 anterior)"),
    Column("residual_moment_Nmm", "N mm", "magnitude of the moment about the head centre that the prescribed rotation "
           "carries (the muscles' and the loads' moment the muscles do not balance)"),
    # solvers
    Column("iterations", "1", "Newton iterations spent on the row (with its cut-back attempts)"),
    Column("increments", "1", "load increments (successful solves) used to reach the row"),
    Column("converged", "1", "1 where the row has a converged solution; 0: no solution, values NaN"),
    Column("success", "1", "1 where the frame has a solution; 0: none, values NaN"),
    Column("bounded_qp", "1", "1 where the pseudo-inverse left the bounds and the null-space QP ran"),
    Column("stabilization_max_N", "N", "largest force of the weak springs on the free cable nodes"),
    Column("adaptive_stabilization_max_N", "N", "largest force of the springs of a stabilised retry"),
    Column("objective", "1", "the recruitment's objective (sum a^2 + sum w c^2 plus the formulation's penalty)"),
    Column("acc_residual", "rad/s^2", "norm of the unreachable part of the measured accelerations (the same for "
           "every solution)"),
    Column("rank", "1", "rank of the model's acceleration map at the frame"),
    Column("solve_ms", "ms", "solve time of the frame"),
    # studies
    Column("case", "1", "index of the case (deficiency: healthy, SS, SS+IS, SS+SC+IS; validation: in the order of "
           "the JSON file)"),
    Column("hand_mass_kg", "kg", "handheld mass"),
    Column("max_translation_si_mm", "mm", "largest translation_si_mm over the angles"),
    Column("max_F_GH_N", "N", "largest F_GH_N over the angles"),
    Column("max_F_MD_N", "N", "largest F_MD_N over the angles"),
    Column("contact_angle_min_deg", "deg", "smallest contact angle over the angles"),
    Column("contact_angle_max_deg", "deg", "largest contact angle over the angles"),
    Column("formulation", "1", "stability formulation (its name; the coupling tables: its index in the JSON)"),
    Column("rigid_<column>", "as the column", "the rigid (2D recruitment) model's value of the column"),
    Column("fe_<column>", "as the column", "the articular-contact model's value of the column"),
    Column("angles", "1", "angles of the coupled run"),
    Column("max_abs_contact_angle_difference_deg", "deg", "largest |contact angle FE - rigid|"),
    Column("mean_contact_angle_difference_deg", "deg", "mean contact angle FE - rigid"),
    Column("max_abs_translation_si_mm", "mm", "largest |translation_si_mm|"),
    Column("max_F_GH_difference_pct", "%", "largest |F_GH FE / F_GH rigid - 1|"),
    Column("wall_s", "s", "wall time of the run"),
    Column("task", "1", "Orthoload S8R task: lateral, anterior or posterior raise"),
    Column("u", "1", "penalty weight of the formulation (contact: the weight on the head's translation, per mm^2)"),
    Column("scale", "1", "perimeter scale of the formulation"),
    Column("frames", "1", "frames of the task"),
    Column("solved", "1", "frames with a solution"),
    Column("rmse_BW_pct", "%BW", "RMS error of the GH force magnitude against in vivo over the solved frames"),
    Column("published_rmse_BW_pct", "%BW", "the same, as Hasan et al. 2025 publish it"),
    Column("max_over_BW_pct", "%BW", "largest overestimation of the magnitude against in vivo"),
    Column("max_under_BW_pct", "%BW", "largest underestimation (negative)"),
    Column("peak_BW_pct", "%BW", "peak predicted magnitude"),
    Column("measured_peak_BW_pct", "%BW", "peak in vivo magnitude"),
    Column("mean_direction_si", "1", "mean direction_si over the solved frames"),
    Column("mean_direction_ap", "1", "mean direction_ap over the solved frames"),
    Column("measured_mean_direction_si", "1", "mean in vivo direction_si"),
    Column("measured_mean_direction_ap", "1", "mean in vivo direction_ap"),
    Column("direction_rmse", "1", "RMS distance of the direction on the glenoid plane from in vivo"),
    Column("direction_error_deg", "deg", "RMS angle between the predicted and in vivo forces"),
    Column("on_perimeter", "1", "fraction of the solved frames on the formulation's perimeter (within 1 %)"),
    Column("median_r_sc", "1", "median r_sc over the solved frames"),
    Column("distracted", "1", "fraction of the solved frames without compression"),
    Column("max_reserve_Nm", "N m", "largest reserve_norm_Nm of the task"),
    Column("ms_per_frame", "ms", "mean solve time per frame"),
    Column("task_s", "s", "wall time of the task"),
    Column("agree_median_pct", "%", "median |magnitude difference| from the published per-frame solution"),
    Column("agree_max_pct", "%", "largest |magnitude difference| from the published per-frame solution"),
    Column("agree_direction_max_deg", "deg", "largest angle between fecontact's and the published force"),
    Column("objective_ratio_median", "1", "median of fecontact's objective over the published solution's"),
    Column("published_infeasible_frames", "1", "frames where the published solution breaks its formulation"),
    Column("translation_si_range_mm", "mm", "range (max - min) of translation_si_mm over the frames in contact of a "
           "raise (in vivo: about 2.5 mm)"),
    Column("translation_ap_range_mm", "mm", "range of translation_ap_mm over the frames in contact of a raise (in "
           "vivo: about 6.0 mm)"),
    Column("translation_max_mm", "mm", "largest translation of the head across the glenoid face (superior and "
           "anterior together) over the frames in contact"),
    Column("max_contact_area_mm2", "mm^2", "largest contact_area_mm2 over the frames in contact"),
    Column("contact_frames", "1", "frames the cap holds (NaN where the formulation was not seen by the cap)"),
    Column("measured_BW_pct", "%BW", "in vivo GH force magnitude"),
    Column("measured_direction_si", "1", "in vivo direction_si"),
    Column("measured_direction_ap", "1", "in vivo direction_ap"),
    Column("<variant>_BW_pct", "%BW", "GH force magnitude of a formulation (its label: name, u and scale)"),
    Column("<variant>_direction_si", "1", "direction_si of a formulation"),
    Column("<variant>_direction_ap", "1", "direction_ap of a formulation"),
    Column("<column>_bs", "as the column", "the finite-element ball-socket model's value"),
    Column("<column>_alg", "as the column", "the algebraic model's value"),
    Column("<column>_rel", "1", "relative difference BS / algebraic - 1 (floor: 0.1 % of the peak)"),
    # uncertainty studies
    Column("output", "1", "an output of the study"),
    Column("input", "1", "an input of the study (its dotted parameter path)"),
    Column("index", "1", "the index: first and total Sobol indices (\"S1\", \"ST\", with \"_conf\" intervals), "
           "mu_star, sigma (Morris), spearman (mc)"),
    Column("value", "1", "the index's value"),
    Column("sample_id", "1", "the sample's number in the design"),
    Column("<input>", "as the parameter", "a sampled input, by its dotted path (a disc offset: #r and #angle)"),
    Column("<column>", "as the column", "a per-angle output of the sample's model, by its column name"),
    Column("sample.<output>", "as the output", "a scalar output of the sample (the same on every row of it)"),
    Column("sample_failed", "1", "1 where the sample's model raised"),
    Column("sample_message", "1", "why the sample failed, or its model's message"),
    Column("sample_wall_s", "s", "wall time of the sample"),
    Column("sample_worker", "1", "the Dask worker that ran the sample"),
    Column("peak_F_GH_N", "N", "largest F_GH_N over a sample's converged angles"),
    Column("peak_F_MD_N", "N", "largest F_MD_N over a sample's converged angles"),
    Column("peak_pressure_MPa", "MPa", "largest max_pressure_MPa over the converged angles of a sample, or over the "
           "frames in contact of a raise"),
    Column("contact_angle_range_deg", "deg", "range (max - min) of the contact angle over a sample's angles"),
    Column("unsolved_angles", "1", "angles of a sample without a converged solution"),
    Column("translation_si_<angle>_mm", "mm", "translation_si_mm at the named abduction angle (30, 90, 150 deg)"),
    Column("solved_fraction", "1", "fraction of a sample's frames with a solution"),
    Column("y", "1", "the Ishigami function's value (the check of a study's set-up)"),
]
VOCABULARY: dict[str, Column] = {c.name: c for c in _COLUMNS}
"""Every column of every output, by name (templates with their placeholder)."""
assert len(VOCABULARY) == len(_COLUMNS), "a column is defined twice"


def _bare(template: str) -> bool:
    """A template that is only a placeholder (``<column>``) names no column by itself."""
    return re.fullmatch(r"<[a-z_]+>", template) is not None


def column(name: str) -> Column:
    """The vocabulary's entry for ``name`` (a concrete name matches its template).

    Parameters
    ----------
    name : str
        A concrete column name.

    Returns
    -------
    Column
        Its entry.

    Raises
    ------
    KeyError
        Where no column of the vocabulary matches.
    """
    if name in VOCABULARY:
        return VOCABULARY[name]
    found = [c for c in _COLUMNS if "<" in c.name and not _bare(c.name) and c.pattern().match(name)]
    if not found:
        raise KeyError(f"{name!r} is no column of the vocabulary")
    return found[0]


MUSCLE_FORCES = tuple(f"F_{m}_N" for m in MUSCLES)
ANGLES = ("alpha_deg", "alpha_gh_deg", "alpha_st_deg")
GH_2D = ("F_GH_N", "F_GH_x_N", "F_GH_y_N", "F_GH_BW", "contact_angle_deg", "r_sc")
"""The joint force of a 2D model (``joint_force.gh_columns``)."""
GH_3D = ("F_GH_x_N", "F_GH_y_N", "F_GH_z_N", "F_GH_N", "F_GH_BW", "F_GH_compression_N", "F_GH_superior_N",
         "F_GH_anterior_N", "r_sc", "direction_si", "direction_ap")
"""The joint force of a 3D model (``joint_force.reaction_columns``)."""
SWEEP = ANGLES + MUSCLE_FORCES + GH_2D
"""The columns of every 2D sweep (Terrier et al. 2008: algebraic, BS and AC)."""
FE = ("head_x_mm", "head_y_mm", "translation_si_mm", "iterations", "increments", "converged")
"""What a finite-element sweep adds (its parts add theirs)."""
AC = ("max_pressure_MPa", "contact_width_mm", "rim_contact")
"""What the cartilage layer adds."""
PERIMETER_FLAGS = tuple(f"inside_{p}" for p in ("circle", "ellipse", "polynomial"))
RECRUITMENT = ("success", "reserve_norm_Nm", "rotator_cuff_share") + PERIMETER_FLAGS + ("solve_ms",)
"""What a recruitment with a stability formulation adds (``stability.frame.frame_columns``)."""
MOTION_3D = (("time_s", "phi_deg", "theta_deg", "psi_deg", "Q_<angle>_Nm") + MUSCLE_FORCES
             + tuple(f"F_{m}_pct_Fmax" for m in MUSCLES) + GH_3D)
"""The columns every run of the 3D rigid model has (``shoulder3d.motion_run.motion_columns``)."""
OSIM_CONTACT = ("translation_si_mm", "translation_ap_mm", "translation_ml_mm", "contact_area_mm2", "max_pressure_MPa",
                "centroid_si_mm", "centroid_ap_mm", "contact_converged")
"""What ``recruit --contact`` adds: the cartilage under each frame's joint force (one-way)."""
OSIM = ("time_s",) + GH_3D + ("a_<muscle>", "reserve_<coordinate>", "acc_residual", "success", "objective",
                             "solve_ms", "rank") + OSIM_CONTACT
"""A recruitment on an OpenSim model (``studies.osim_recruit.recruit_columns``)."""
FRAMES_2D = "F_GH: the force of the glenoid on the humerus, in the scapula frame (x lateral, y superior)"
FRAMES_3D = ("F_GH: the force of the glenoid on the humerus, in the thorax frame of Table 1 (X lateral, Y anterior, "
             "Z superior); glenoid-frame components: the load on the glenoid")
FRAMES_OSIM = ("F_GH: the force on the scapula, in OpenSim's ground frame (Hasan et al. 2025's Fx, Fy, Fz); "
               "glenoid-frame components in the frame of the model's glenoid markers")


@dataclass(frozen=True)
class Output:
    """A table a command writes: its ``key``, its file, the commands that write it, its
    columns (names or templates, in their order; a run may leave some out, and a
    finite-element model's parts may add theirs) and the frame of its forces.

    Parameters
    ----------
    key : str
        The output's key.
    file : str
        Its file name.
    commands : str
        The commands that write it.
    columns : tuple of str
        Its column names or templates, in order.
    frame : str
        The frame of its forces.
    open_ended : bool
        Whether parts a user adds may add columns of their own.
    notes : tuple of str
        Notes printed with it in the column reference.
    """

    key: str
    file: str
    commands: str
    columns: tuple[str, ...]
    frame: str = ""
    open_ended: bool = False
    """Whether parts a user adds may add columns of their own."""
    notes: tuple[str, ...] = field(default_factory=tuple)


SWEEP_AC3D = (ANGLES + MUSCLE_FORCES + GH_3D
              + ("head_x_mm", "head_y_mm", "head_z_mm", "translation_si_mm", "translation_ap_mm", "contact_area_mm2",
                 "max_pressure_MPa", "centroid_si_mm", "centroid_ap_mm", "rim_contact", "residual_moment_Nmm")
              + tuple(f"{m.lower()}_wrap_deg" for m in MUSCLES) + ("iterations", "increments", "converged"))
"""The columns of a sweep of the 3D articular-contact model."""
FRAMES_AC3D = ("F_GH: the force of the glenoid on the humerus, in the scapula frame of Terrier et al. 2010's Table 1 "
               "(X lateral, Y anterior, Z superior; origin at the head centre at rest); glenoid-frame components, "
               "translations and centroids: in the cap's glenoid frame (tilted by its inclination and version), "
               "F_GH split as the load on the glenoid")

FE_PARTS = ("md_length_mm", "md_wrap_deg", "md_wrapped_nodes", "ss_wrap_deg", "ss_wrapped_nodes",
            "stabilization_max_N", "adaptive_stabilization_max_N")
"""The columns the standard parts of the 2D finite-element shoulder report."""

OUTPUTS: dict[str, Output] = {o.key: o for o in [
    Output("sweep", "sweep.csv", "fecontact sweep --model algebraic, bs, ac", SWEEP + FE + FE_PARTS + AC, FRAMES_2D,
           True,
           ("the algebraic model has the first 15 columns; the FE models add the head and solver columns and their "
            "parts' (AC: the cartilage's)",)),
    Output("sweep-ac3d", "sweep.csv", "fecontact sweep --model ac3d", SWEEP_AC3D, FRAMES_AC3D, True),
    Output("recruit-2d", "recruit.csv", "fecontact recruit --model 2d", SWEEP + RECRUITMENT, FRAMES_2D),
    Output("recruit-3d", "recruit.csv", "fecontact recruit --model 3d", MOTION_3D + RECRUITMENT, FRAMES_3D),
    Output("recruit3d", "recruit3d.csv", "fecontact recruit3d", MOTION_3D + ("success", "bounded_qp", "solve_ms"),
           FRAMES_3D),
    Output("recruit-thoracoscapular", "recruit.csv", "fecontact recruit --model thoracoscapular", OSIM, FRAMES_OSIM),
    Output("deficiency", "deficiency.csv", "fecontact study deficiency",
           ("case", "alpha_deg", "translation_si_mm", "head_x_mm", "contact_angle_deg", "F_GH_N", "F_MD_N",
            "max_pressure_MPa", "converged"), FRAMES_2D),
    Output("load", "load.csv", "fecontact study load",
           ("hand_mass_kg", "max_translation_si_mm", "max_F_GH_N", "max_F_MD_N", "contact_angle_min_deg",
            "contact_angle_max_deg", "max_pressure_MPa")),
    Output("coupling", "coupling.csv", "fecontact study coupling",
           ("formulation", "alpha_deg", "rigid_<column>", "fe_<column>", "translation_si_mm", "converged"),
           FRAMES_2D),
    Output("coupling-summary", "coupling_summary.csv", "fecontact study coupling",
           ("formulation", "angles", "converged", "max_abs_contact_angle_difference_deg",
            "mean_contact_angle_difference_deg", "max_abs_translation_si_mm", "max_F_GH_difference_pct", "wall_s")),
    Output("stability-summary", "stability_summary.csv", "fecontact study stability",
           ("task", "formulation", "u", "scale", "frames", "solved", "rmse_BW_pct", "max_over_BW_pct",
            "max_under_BW_pct", "peak_BW_pct", "measured_peak_BW_pct", "mean_direction_si", "mean_direction_ap",
            "measured_mean_direction_si", "measured_mean_direction_ap", "direction_rmse") + PERIMETER_FLAGS
           + ("on_perimeter", "median_r_sc", "distracted", "rotator_cuff_share", "max_reserve_Nm", "ms_per_frame",
              "task_s"), FRAMES_3D),
    Output("stability-summary-thoracoscapular", "stability_summary.csv",
           "fecontact study stability --model thoracoscapular",
           ("task", "formulation", "u", "scale", "frames", "solved", "rmse_BW_pct", "published_rmse_BW_pct",
            "max_over_BW_pct", "max_under_BW_pct", "peak_BW_pct", "measured_peak_BW_pct", "direction_error_deg",
            "mean_direction_si", "mean_direction_ap", "measured_mean_direction_si", "measured_mean_direction_ap",
            "agree_median_pct", "agree_max_pct", "agree_direction_max_deg", "objective_ratio_median",
            "published_infeasible_frames", "translation_si_range_mm", "translation_ap_range_mm", "translation_max_mm",
            "peak_pressure_MPa", "max_contact_area_mm2", "contact_frames", "task_s"), FRAMES_OSIM),
    Output("stability-frames", "frames_<task>.csv", "fecontact study stability (either model)",
           ("time_s", "measured_BW_pct", "measured_direction_si", "measured_direction_ap", "<variant>_BW_pct",
            "<variant>_direction_si", "<variant>_direction_ap")),
    Output("validate", "validate.csv", "fecontact validate",
           ("case", "alpha_deg", "<column>_bs", "<column>_alg", "<column>_rel"), FRAMES_2D),
    Output("indices", "indices.csv", "fecontact study uncertainty", ("output", "input", "index", "value")),
    Output("samples", "samples/*.parquet", "fecontact study uncertainty",
           ("sample_id", "alpha_deg", "<input>", "converged", "<column>", "sample.<output>", "sample_failed",
            "sample_message", "sample_wall_s", "sample_worker"), "",
           notes=("per-angle outputs by their column names; the sample's scalar outputs as sample.<output>",)),
]}
"""Every table of every command, by file and command."""


def header_problems(header, output: Output, extra=()) -> list[str]:
    """The names of ``header`` that neither the output's columns nor ``extra`` name.

    Parameters
    ----------
    header : sequence of str
        The names of a table's header.
    output : Output
        The output the table is.
    extra : sequence of str
        Further names allowed.

    Returns
    -------
    list of str
        The unknown names (empty where all are known).
    """
    allowed = [column(c) if "<" not in c else Column(c, "", "") for c in output.columns]
    names = list(extra)
    return [h for h in header if h not in names and not any(c.pattern().match(h) for c in allowed)]


def markdown() -> str:
    """The column reference (``docs/columns.md``): every column with its unit and meaning,
    then every output with its columns and frame.

    Returns
    -------
    str
        The page, in Markdown.
    """
    intro = (__doc__ or "").split("\n\n", 1)[1].replace("``", "`")
    md = ["# Columns of fecontact's outputs", "",
          "Generated from `fecontact.core.columns.markdown()`; `tests/test_columns.py` keeps this page equal to it "
          "(`FECONTACT_WRITE_DOCS=1` rewrites it) and checks every command's header against it.", "",
          *[line.strip() for line in intro.splitlines()], "",
          "## Every column", "", "| column | unit | meaning |", "| --- | --- | --- |"]
    md += [f"| `{c.name}` | {c.unit} | {c.meaning} |" for c in _COLUMNS]
    md += ["", "## Every output", ""]
    for o in OUTPUTS.values():
        md += [f"### {o.file} ({o.commands})", ""]
        if o.frame:
            md += [f"Frame: {o.frame}.", ""]
        md += [f"Note: {n}." for n in o.notes] + ([""] if o.notes else [])
        if o.open_ended:
            md += ["Parts a user adds to a finite-element model add their outputs as further columns.", ""]
        md += ["Columns: " + ", ".join(f"`{c}`" for c in o.columns) + ".", ""]
    return "\n".join(md).rstrip() + "\n"
