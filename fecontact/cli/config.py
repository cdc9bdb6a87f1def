"""``fecontact config``: every parameter as a TOML file to start from."""

from __future__ import annotations

from . import options


def add(sub) -> None:
    cf = sub.add_parser("config", help="write the parameters (defaults or FILE plus options) as TOML",
                        description="Write every parameter as a TOML file to start a config from.")
    options.add_parameter_options(cf)
    options.add_output(cf, help_text="file to write", metavar="FILE.toml")
    cf.set_defaults(run=run)


def run(args) -> int:
    from ..io.config import config_text
    from ..io.result_folder import write_file_atomically

    params = options.shoulder_parameters(args)
    text = config_text(params, options.fe_parameters(args), options.shoulder3d_parameters(args.config))
    path = write_file_atomically(args.out, text, args.force)
    print(f"parameters written to {path}")
    return options.EXIT_OK
