"""``fecontact study uncertainty``: sampling, execution on Dask, the Parquet data set and
the sensitivity analysis of a model's outputs over the ranges of its inputs."""

from __future__ import annotations

import hashlib
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

from ..errors import InputError, Interrupted, SolverError
from ..io.files import json_text
from ..io.sample_store import STUDY_FILE, check_resumable
from ..studies.uncertainty.runner import stop
from . import options

MAX_WORKERS = 1024
"""--workers: processes of one machine's local cluster (a larger cluster: --scheduler)."""


def add_arguments(st) -> None:
    from ..studies.uncertainty.adapters import MODELS, adapter
    from ..studies.uncertainty.design import (
        DEFAULT_METHOD,
        DEFAULT_SAMPLES,
        DEFAULT_SEED,
        MAX_SAMPLES,
        MAX_SEED,
        METHODS,
    )

    formulation, task = options.default_of(adapter, "formulation"), options.default_of(adapter, "task")
    st.add_argument("--model", default=None, help=f"uncertainty: {', '.join(MODELS)}; ac (default), bs, algebraic, "
                    "stability "
                    "(a formulation against the in vivo force), thoracoscapular (the same on the OpenSim model) or "
                    "ishigami (the check of the indices); stability: 3d "
                    "(default, the six-muscle model) or thoracoscapular (the OpenSim model of Hasan et al. 2025; "
                    "needs the extra opensim)")
    st.add_argument("--ranges", metavar="FILE.toml", help="uncertainty: the inputs' ranges (see --example-ranges)")
    st.add_argument("--method", default=DEFAULT_METHOD, help=f"uncertainty: {', '.join(METHODS)} "
                    f"(default {DEFAULT_METHOD})")
    st.add_argument("--samples", type=options.whole_number(2, MAX_SAMPLES), default=DEFAULT_SAMPLES, metavar="N",
                    help="uncertainty: base samples (Sobol: a power of 2, N (inputs + 2) runs; Morris: "
                    f"trajectories; mc: runs); default {DEFAULT_SAMPLES}")
    st.add_argument("--seed", type=options.whole_number(0, MAX_SEED), default=DEFAULT_SEED,
                    help=f"uncertainty: the sampling seed, 0 to {MAX_SEED} (default {DEFAULT_SEED})")
    st.add_argument("--workers", type=options.whole_number(1, MAX_WORKERS), default=None, metavar="K",
                    help=f"uncertainty: processes of the local Dask cluster, 1 to {MAX_WORKERS} (default: the "
                    "machine's cores)")
    st.add_argument("--scheduler", metavar="ADDRESS", help="uncertainty: run on an existing Dask cluster, "
                    "e.g. tcp://host:8786")
    st.add_argument("--resume", action="store_true", help="uncertainty: continue the study in --out, "
                    "skipping the samples already stored")
    st.add_argument("--example-ranges", action="store_true", help="uncertainty: print a commented ranges file")
    st.add_argument("--formulation", default=formulation, help="uncertainty, --model stability or thoracoscapular: "
                    f"the formulation (default {formulation}); thoracoscapular also contact: the 3D glenoid cap holds "
                    "the joint force (ranges of the cap's thickness, modulus, head and glenoid radii by default)")
    st.add_argument("--task", default=task, help="uncertainty, --model stability or thoracoscapular: the "
                    f"Orthoload task (default {task})")


STUDY_FILES = ("study.json", "samples", "summary.json", "report.md", "indices.csv", "indices.png", "bands.png",
               "scatter.png", "runs.json")
"""The entries a study writes into ``--out`` (``--force`` drops these, and only these)."""


def run(args) -> int:
    from ..io.study_folder import StudyFolder
    from ..studies.uncertainty.ranges import EXAMPLE

    if args.example_ranges:
        print(EXAMPLE, end="")
        return options.EXIT_OK
    if not args.out:
        raise InputError("--out", "required: the study's folder")
    folder = StudyFolder(args.out, STUDY_FILES, args.force, args.resume)
    folder.check()                                 # before the model and the maps are built
    study = prepare(args)
    with folder:
        if args.resume:
            check_resumable(folder.out, study["definition"])
        client = _client(args)                     # the scheduler answers before anything is written
        try:
            folder.start({STUDY_FILE: json_text(study["definition"])})
            t0 = time.perf_counter()
            stored, failed = execute(client, study, args)
            wall = time.perf_counter() - t0
        except (KeyboardInterrupt, Interrupted) as err:
            raise _interrupted(err, study, args) from None
        finally:
            stop(client)
        try:
            return report(folder, study, args, stored, failed, wall)
        except (KeyboardInterrupt, Interrupted) as err:
            raise _interrupted(err, study, args, " (the previous report, if any, as it was)") from None


def _interrupted(err: BaseException, study: dict, args, report: str = "") -> Interrupted:
    """The interruption, saying what is kept: every stored sample."""
    if isinstance(err, Interrupted):
        name, code = err.signal_name, err.code
    else:
        name, code = "SIGINT", options.EXIT_INTERRUPTED
    n = len(study["store"].stored_ids()) if "store" in study else 0
    return Interrupted(name, code, f"{n} stored samples kept in {args.out}{report}; --resume continues the study")


def prepare(args) -> dict:
    """Everything checked before anything is written: the model, the ranges, the samples."""
    from ..io.config import read_toml
    from ..studies.sweep import sweep_angles
    from ..studies.uncertainty import design
    from ..studies.uncertainty.adapters import ThoracoscapularCartilage, ThoracoscapularStability, adapter
    from ..studies.uncertainty.ranges import check_ranges, parse_ranges, problem

    design.check_design(args.method, args.samples, args.seed)     # before a model (or its maps) is built
    angles = sweep_angles(args.start, args.stop, args.step)
    maps, maps_file = None, None
    if args.model == "thoracoscapular":
        from ..stability.formulations import CARTILAGE

        chosen = ThoracoscapularCartilage if args.formulation == CARTILAGE else ThoracoscapularStability
        _ranges_given(args, chosen.default_ranges)                     # before the maps are built
        from ..osim.tasks import model_path, motion_path
        from .recruit_osim import motion_maps

        model_file, motion_file = model_path(args.task), motion_path(args.task)  # the task is checked here
        maps, maps_file, _ = motion_maps(model_file, motion_file, args.cache, False)
    model = adapter(args.model or "ac", angles, options.shoulder_parameters(args), options.fe_parameters(args),
                    args.formulation, args.task, maps)
    base = model.base()
    if args.ranges:
        data, source = read_toml(args.ranges, "ranges"), str(args.ranges)
    else:
        data, source = _ranges_given(args, model.default_ranges), "--ranges"
    ranges = parse_ranges(data, base, source)
    check_ranges(ranges, base, model.build, source)
    prob = problem(ranges)
    rows = design.samples(args.method, prob, args.samples, args.seed)
    definition = {"model": model.name, "method": args.method, "samples": args.samples, "seed": args.seed,
                  "ranges": data, "angles_deg": [float(a) for a in angles] if model.per_angle else [],
                  "base_sha256": hashlib.sha256(json.dumps(base, sort_keys=True).encode()).hexdigest()}
    if maps_file is not None:
        definition["maps"] = maps_file.name                # named by the model's and motion's SHA-256
    return {"adapter": model, "base": base, "ranges": ranges, "problem": prob, "rows": rows,
            "definition": definition}


def _ranges_given(args, default_ranges):
    """The model's default ranges, where ``--ranges`` is not given; refused where it has none."""
    if not args.ranges and default_ranges is None:
        raise InputError("--ranges", f"required for --model {args.model or 'ac'} (see --example-ranges)")
    return default_ranges


def _client(args):
    from ..studies.uncertainty.runner import connect, local_cluster

    if args.scheduler:
        return connect(args.scheduler)
    return local_cluster(args.workers or os.cpu_count() or 1)


def execute(client, study: dict, args) -> tuple[int, int]:
    """Run the samples not yet stored (or stored but bad, which are said and recomputed);
    returns (good samples already stored, failed now)."""
    from ..io.sample_store import SampleStore
    from ..studies.uncertainty.runner import run_samples

    token = study_token(study["definition"])
    store = study["store"] = SampleStore(args.out, study["problem"]["names"], token)
    done, bad = store.check() if args.resume else (set(), {})
    if bad:
        first = min(bad)
        print(f"{len(bad)} stored samples are recomputed: they cannot be used (sample {first}: {bad[first]})",
              file=sys.stderr)
    todo = [i for i in range(len(study["rows"])) if i not in done]
    bar = _progress(len(study["rows"]), len(done))

    def progress(result, failed):
        bar.update(1)
        bar.set_postfix(failed=failed)

    try:
        failed = run_samples(client, study["adapter"], study["base"], study["ranges"], study["rows"], todo,
                             store.write, progress, token)
    finally:
        bar.close()
    return len(done), failed


def study_token(definition: dict) -> str:
    """The study's name on the cluster and in its samples: the definition's SHA-256."""
    return definition["base_sha256"][:8] + hashlib.sha256(
        json.dumps(definition, sort_keys=True, default=str).encode()).hexdigest()[:8]


def _progress(total: int, initial: int):
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, unit="sample", file=sys.stderr, disable=None,
                desc="samples", dynamic_ncols=True)


def report(folder, study: dict, args, stored_before: int, failed_now: int, wall: float) -> int:
    """The analysis of every stored sample: summary.json, report.md, indices.csv, runs.json
    and the figures, replacing the previous report whole. Exit 3 when every sample failed
    (the samples and the summary say why)."""
    from ..io.files import write_json, write_text
    from ..io.reports import uncertainty_markdown
    from ..studies.uncertainty.analysis import analyse

    frame = study["store"].read(range(len(study["rows"])))
    first = frame.groupby("sample_id", sort=True).first()
    failed = first["sample_failed"].to_numpy(bool)
    names = study["problem"]["names"]
    x = first[names].to_numpy(dtype=float)
    scalars = {s: first[f"sample.{s}"].to_numpy(dtype=float) if f"sample.{s}" in first else np.full(len(first), np.nan)
               for s in study["adapter"].scalars}
    everything_failed = bool(failed.all())
    result: dict = ({"outputs": {}, "ranking": {}, "failed_samples": int(failed.sum())} if everything_failed else
                    analyse(args.method, study["problem"], x, scalars, failed, args.seed))
    computed = len(first) - stored_before
    runs_log = _log_run(folder.out, wall, computed, args)
    summary = {**study["definition"], "runs": len(study["rows"]), "stored": int(len(first)),
               "computed_now": int(computed), "failed_samples": result["failed_samples"],
               "failed_now": failed_now, "wall_s": wall,
               "samples_cpu_s": float(first["sample_wall_s"].sum()), "run_log": runs_log,
               "total_wall_s": float(sum(r["wall_s"] for r in runs_log)),
               "samples_per_s": computed / wall if wall > 0 and computed else None,
               "workers": args.workers or ("scheduler " + args.scheduler if args.scheduler else os.cpu_count()),
               "ranking": result["ranking"], "outputs": result["outputs"]}
    with folder.report() as staging:
        write_json(staging / "runs.json", runs_log)
        write_json(staging / "summary.json", summary)
        if not everything_failed:
            write_text(staging / "report.md", uncertainty_markdown(summary))
            write_text(staging / "indices.csv", _indices_csv(result))
            _figures(staging, study, args, frame, first, result)
    if everything_failed:
        i = int(first.index[0])
        raise SolverError(f"every one of the {len(first)} samples failed (sample {i}: "
                          f"{first['sample_message'].iloc[0]}); the samples and summary.json are in {args.out}")
    print(f"{summary['stored']} of {summary['runs']} samples stored ({computed} now, {wall:.1f} s), "
          f"{result['failed_samples']} failed; written to {args.out}")
    for name, order in result["ranking"].items():
        print(f"  {name}: {' > '.join(order)}")
    return options.EXIT_OK


def _log_run(out: Path, wall: float, computed: int, args) -> list:
    """This run appended to the study's log of runs (a resumed study keeps its history)."""
    path = out / "runs.json"
    try:
        log = json.loads(path.read_text()) if path.is_file() else []
    except (OSError, ValueError):
        log = []
    if not isinstance(log, list):
        log = []
    log.append({"finished": time.strftime("%Y-%m-%dT%H:%M:%S"), "wall_s": wall, "computed": int(computed),
                "workers": args.workers, "scheduler": args.scheduler})
    return log


def _indices_csv(result: dict) -> str:
    lines = ["output,input,index,value"]
    for name, entry in result["outputs"].items():
        for group, values in entry["indices"].items():
            lines += [f"{name},{group},{k},{v:.6g}" for k, v in values.items()]
    return "\n".join(lines) + "\n"


def _figures(out: Path, study: dict, args, frame, first, result) -> None:
    from ..plotting import uncertainty as fig

    fig.indices_figure(out / "indices.png", args.method, result)
    adapter = study["adapter"]
    if adapter.per_angle:
        column = adapter.per_angle[0]
        fig.bands_figure(out / "bands.png", frame, column, column)
    target = adapter.scalars[0]
    order = result["ranking"].get(target)
    if order:
        variable = next(v for v in study["problem"]["names"] if v.split("#")[0] == order[0])
        fig.scatter_figure(out / "scatter.png", first[variable].to_numpy(float),
                           first[f"sample.{target}"].to_numpy(float), variable, target)
