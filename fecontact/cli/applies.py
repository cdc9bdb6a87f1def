"""Options refused where they do nothing: one mechanism for every command.

Each command keeps a table of the options that apply only to some of its models,
formulations or studies (option's ``dest`` -> ``Applies``); an option the user gave (a value
other than its default) where its rule says it does nothing is refused, naming the flag and
what it is for: one line, exit 2, before anything is computed or written. An option without
a rule applies everywhere.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Iterator
from dataclasses import dataclass

from ..errors import InputError

DEFAULTS = "option_defaults"
"""The attribute of the parsed arguments that holds each option's (default, flag)."""


@dataclass(frozen=True)
class Applies:
    """When an option does something, and what it is for.

    Parameters
    ----------
    when : callable
        ``when(args) -> bool``: whether the option does something for the parsed arguments.
    to : str
        What it is for, as the error says it (``"--model thoracoscapular"``).
    """

    when: Callable[[argparse.Namespace], bool]
    to: str


def remember_defaults(parser: argparse.ArgumentParser) -> None:
    """Keep each option's default and flag with the parsed arguments (call it after the last
    option is added), so that ``given`` can tell the options the user gave.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        A command's parser.
    """
    parser.set_defaults(**{DEFAULTS: {a.dest: (a.default, a.option_strings[-1]) for a in parser._actions
                                      if a.option_strings and a.dest not in ("help", DEFAULTS)}})


def given(args: argparse.Namespace) -> Iterator[tuple[str, str]]:
    """The options given a value other than their default.

    Parameters
    ----------
    args : argparse.Namespace
        Arguments parsed by a parser of ``remember_defaults``.

    Returns
    -------
    iterator of (str, str)
        (dest, flag) of each, in the parser's order.
    """
    for dest, (default, flag) in getattr(args, DEFAULTS).items():
        if getattr(args, dest) != default:
            yield dest, flag


def refuse_inapplicable(args: argparse.Namespace, table: dict[str, Applies], here: str) -> None:
    """Refuse the first option given where its rule in ``table`` says it does nothing.

    Parameters
    ----------
    args : argparse.Namespace
        Arguments parsed by a parser of ``remember_defaults``.
    table : dict of str to Applies
        Option dest -> its rule (options without one apply everywhere).
    here : str
        What was asked, for the error (``"--model 3d --stability none"``).

    Raises
    ------
    InputError
        Naming the flag, what it is for and what was asked.
    """
    for dest, flag in given(args):
        rule = table.get(dest)
        if rule is not None and not rule.when(args):
            raise InputError(flag, f"only for {rule.to}, not for {here}: it does nothing there")


def for_values(name: str, *values: str, label: str | None = None) -> Applies:
    """The rule of an option for some values of another option (``--model 2d`` or ``3d``).

    Parameters
    ----------
    name : str
        The other option's dest (``"model"``).
    *values : str
        The values it applies to.
    label : str, optional
        The other option's flag, as the error says it (default ``--`` and ``name``).

    Returns
    -------
    Applies
        True where ``args.<name>`` is one of ``values``.
    """
    flag = label or f"--{name.replace('_', '-')}"
    return Applies(lambda args: getattr(args, name) in values, f"{flag} {' or '.join(values)}")
