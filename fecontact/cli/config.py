"""``fecontact config``: every parameter as a TOML file to start from."""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError
from . import options


def add(sub) -> None:
    cf = sub.add_parser("config", help="write the parameters (defaults or FILE plus options) as TOML",
                        description="Write every parameter as a TOML file to start a config from.")
    options.add_parameter_options(cf)
    options.add_output(cf, help_text="file to write", metavar="FILE.toml")
    cf.set_defaults(run=run)


def run(args) -> int:
    from ..io.config import save_parameters
    from ..shoulder2d.fe_parameters import FEParameters

    params = options.shoulder_parameters(args)
    path = Path(args.out)
    if path.exists() and not args.force:
        raise InputError("--out", f"{path} exists; pass --force to overwrite it")
    save_parameters(params, path, options.fe_parameters(args) or FEParameters())
    print(f"parameters written to {path}")
    return options.EXIT_OK
