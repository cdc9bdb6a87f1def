"""``fecontact verify``: the kernel's verification cases against analytical references."""

from __future__ import annotations

from . import options


def add(sub) -> None:
    ve = sub.add_parser("verify", help="verify the finite-element kernel against analytical solutions",
                        description="Run the kernel's verification cases (homogeneous deformations, "
                        "patch test and Jacobians, Cook's membrane at nu = 0.4999, Hertz contact, "
                        "the head pressed into the cartilage layer on three meshes, a cable over a "
                        "pulley, Newton convergence); print a table and write OUT/verify.json. "
                        "Exit 0 only if every check passes.")
    options.add_output(ve, required=False, help_text="folder for verify.json (default: none)")
    ve.set_defaults(run=run)


def _line(r: dict) -> str:
    mark = "ok  " if r["passed"] else "FAIL"
    return (f"{mark} {r['case']:28s} {r['quantity'][:70]:70s} {r['value']:12.6g} "
            f"ref {r['reference']:12.6g} err {r['rel_error']:9.2e} tol {r['tolerance']:8.2g}")


def run(args) -> int:
    from ..io.files import ensure_dir, prepare_output, write_json
    from ..studies.verification import run_all

    out = prepare_output(args.out, ("verify.json",), args.force) if args.out else None
    records = run_all(lambda r: print(_line(r)))
    failed = [r for r in records if not r["passed"]]
    print(f"{len(records) - len(failed)} passed, {len(failed)} failed")
    if out is not None:
        write_json(ensure_dir(out) / "verify.json", records)
    return options.EXIT_OK if not failed else options.EXIT_SOLVER
