"""Loading an OpenSim model for recruitment: the ``opensim`` package (optional), the model's
coordinates, muscles and reserve actuators, and the checks a motion must pass against it."""

from __future__ import annotations

from dataclasses import dataclass

from ..core import checks
from ..core.text_files import regular_file
from ..errors import InputError

INSTALL = "pip install 'fecontact[opensim]'"
GLENOID_MARKERS = ("Glenoid_Center", "HumHead_Center", "Glenoid_Edge")
"""The markers of Hasan et al. 2025's glenoid frame: cavity centre, head centre, cavity edge."""
GH_JOINT = "GlenoHumeral"
SUPPORTED_MUSCLES = ("Millard2012EquilibriumMuscle",)
"""The muscle types whose maps are what recruitment assumes (a rigid tendon, a force a AF + PF
linear in the activation; validated against the published solutions of Hasan et al. 2025).
Thelen2003Muscle, the other common type, implements neither a rigid tendon nor the absence of
activation dynamics in OpenSim 4, and its force-velocity relation depends on the activation."""
MUSCLE_PARAMETERS = {
    "max_isometric_force": ("getMaxIsometricForce", dict(low=0.0, low_open=True)),
    "optimal_fiber_length": ("getOptimalFiberLength", dict(low=0.0, low_open=True)),
    "tendon_slack_length": ("getTendonSlackLength", dict(low=0.0)),
    "pennation_angle_at_optimal": ("getPennationAngleAtOptimalFiberLength", dict(low=0.0, high=1.5707963267948966,
                                                                                  high_open=True)),
    "max_contraction_velocity": ("getMaxContractionVelocity", dict(low=0.0, low_open=True)),
}
"""Each muscle parameter the maps use: its OpenSim getter and its allowed range (in SI units,
radians; finite)."""


def opensim_package(field: str = "model"):
    """The ``opensim`` module, imported on demand (an optional dependency).

    Parameters
    ----------
    field : str, optional
        The input field an error names (default ``"model"``).

    Returns
    -------
    module
        The ``opensim`` package.

    Raises
    ------
    InputError
        Where ``opensim`` is not installed: a one-line error naming the install command
        (``pip install 'fecontact[opensim]'``, CPython 3.11-3.13).
    """
    try:
        import opensim
    except ImportError:
        raise InputError(field, f"OpenSim models need the package opensim (CPython 3.11-3.13): {INSTALL}") from None
    return opensim


@dataclass(frozen=True)
class ModelLayout:
    """What recruitment needs to know of a model: names in the model's own orders.

    Parameters
    ----------
    coordinates : tuple of str
        The model's coordinates, in its coordinate set's order.
    rotational : tuple of bool
        For each coordinate, whether it is an angle (rad; otherwise a translation, m).
    coordinate_joints : tuple of str
        For each coordinate, the name of its joint.
    muscles : tuple of str
        The model's muscles, in its order (the first unknowns of recruitment).
    reserves : tuple of str
        The model's coordinate actuators (reserves), in its actuator order.
    reserve_coordinates : tuple of str
        For each reserve, the coordinate it acts on.
    """

    coordinates: tuple[str, ...]
    rotational: tuple[bool, ...]
    coordinate_joints: tuple[str, ...]
    muscles: tuple[str, ...]
    reserves: tuple[str, ...]
    reserve_coordinates: tuple[str, ...]


def load_model(path, field: str = "model_path"):
    """Load and initialise an OpenSim model.

    Parameters
    ----------
    path : str or pathlib.Path
        The model file (``.osim``).
    field : str, optional
        The input field an error names (default ``"model_path"``).

    Returns
    -------
    opensim.Model
        The model, with its system initialised (OpenSim's log turned off: its errors are
        raised, as one line).

    Raises
    ------
    InputError
        Where ``opensim`` is missing, the path is not a regular file, or OpenSim cannot load
        it (its exception becomes a one-line error).
    """
    osim = opensim_package(field)
    path = regular_file(path, field)
    osim.Logger.setLevelString("off")    # its errors become one-line InputErrors; its log would add lines
    try:
        model = osim.Model(str(path))
        model.initSystem()
    except Exception as err:          # OpenSim raises RuntimeError with a C++ trace
        first = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
        raise InputError(field, f"{path}: OpenSim cannot load it ({first[:160]})") from None
    return model


def layout(model, field: str = "model_path") -> ModelLayout:
    """The model's coordinates, muscles and coordinate actuators (its reserves), with checks.

    Parameters
    ----------
    model : opensim.Model
        A loaded model (``load_model``).
    field : str, optional
        The input field an error names (default ``"model_path"``).

    Returns
    -------
    ModelLayout
        The names in the model's orders.

    Raises
    ------
    InputError
        Where the model has no muscles, a muscle of a type or with parameters the maps cannot
        use (``check_muscles``), no joint named ``GlenoHumeral``, or lacks one of the glenoid
        markers of Hasan et al. 2025 (``Glenoid_Center``, ``HumHead_Center``,
        ``Glenoid_Edge``).
    """
    osim = opensim_package(field)
    cs = model.getCoordinateSet()
    coords = [cs.get(i) for i in range(cs.getSize())]
    muscles = model.getMuscles()
    acts = model.getActuators()
    reserves = [osim.CoordinateActuator.safeDownCast(acts.get(i)) for i in range(acts.getSize())]
    reserves = [r for r in reserves if r is not None]
    if muscles.getSize() == 0:
        raise InputError(field, "the model has no muscles to recruit")
    check_muscles(muscles, field)
    if not model.getJointSet().contains(GH_JOINT):
        raise InputError(field, f"the model has no joint named {GH_JOINT!r} (the glenohumeral joint)")
    markers = model.getMarkerSet()
    missing = [n for n in GLENOID_MARKERS if not markers.contains(n)]
    if missing:
        raise InputError(field, f"the model lacks the glenoid markers {', '.join(missing)} (Hasan et al. 2025)")
    return ModelLayout(tuple(c.getName() for c in coords),
                       tuple(c.getMotionType() == 1 for c in coords),
                       tuple(c.getJoint().getName() for c in coords),
                       tuple(muscles.get(i).getName() for i in range(muscles.getSize())),
                       tuple(r.getName() for r in reserves),
                       tuple(r.get_coordinate() for r in reserves))


def check_muscles(muscles, field: str = "model_path") -> None:
    """Every muscle of a type the maps support, its parameters finite and in range; checked
    when the model is loaded, before any frame is computed.

    Parameters
    ----------
    muscles : opensim.SetMuscles
        The model's muscles (``model.getMuscles()``).
    field : str, optional
        The input field an error names (default ``"model_path"``).

    Raises
    ------
    InputError
        Naming the first muscle of another type than ``SUPPORTED_MUSCLES`` (and its type), or
        the first muscle and parameter of ``MUSCLE_PARAMETERS`` that is not finite or out of
        its range (a NaN ``max_isometric_force``, a negative ``optimal_fiber_length``).
    """
    for i in range(muscles.getSize()):
        muscle = muscles.get(i)
        name, kind = muscle.getName(), muscle.getConcreteClassName()
        if kind not in SUPPORTED_MUSCLES:
            raise InputError(field, f"muscle {name!r} is a {kind}; supported: {', '.join(SUPPORTED_MUSCLES)} (the "
                             "maps need a rigid tendon and a force linear in the activation)")
        for parameter, (getter, allowed) in MUSCLE_PARAMETERS.items():
            try:
                checks.number(parameter, getattr(muscle, getter)(), **allowed)
            except InputError as err:
                raise InputError(field, f"muscle {name!r} ({kind}): {err}") from None


def check_columns(columns, lay: ModelLayout, field: str = "motion_path") -> list[int]:
    """The motion column of each model coordinate.

    Parameters
    ----------
    columns : sequence of str
        The motion file's column names (without ``time``).
    lay : ModelLayout
        The model's layout.
    field : str, optional
        The input field an error names (default ``"motion_path"``).

    Returns
    -------
    list of int
        For each coordinate of ``lay``, in its order, the index of its column.

    Raises
    ------
    InputError
        Where a coordinate has no column, or a column is not a coordinate of the model.
    """
    extra = [c for c in columns if c not in lay.coordinates]
    missing = [c for c in lay.coordinates if c not in columns]
    if extra or missing:
        said = (f"columns {', '.join(extra[:4])} are not coordinates of the model" if extra else
                f"the model's coordinates {', '.join(missing[:4])} have no column")
        raise InputError(field, f"{said} ({len(lay.coordinates)} coordinates expected)")
    return [list(columns).index(c) for c in lay.coordinates]
