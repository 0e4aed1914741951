"""``febeam poles MODEL``: complex poles omega* = omega_r* + i omega_i* of every mode."""

from __future__ import annotations

import argparse

from ..modal import modes, poles
from ._common import add_json_arg, add_model_arg, load, positive_int
from ._modal_table import emit

HELP = "complex poles of a model: damped frequency omega_r* and optimal decay exponent omega_i* per mode"


def add_args(parser: argparse.ArgumentParser) -> None:
    """Declare the options of this subcommand on ``parser``."""
    add_model_arg(parser)
    parser.add_argument("--n", type=positive_int, default=6, help="number of modes (default 6)")
    parser.add_argument("--method", choices=("auto", "proportional", "state-space"), default="auto",
                        help="pole solver: exact proportional shortcut, or the general state-space "
                             "(quadratic eigenvalue) path (default: auto)")
    add_json_arg(parser)


def run(args: argparse.Namespace) -> int:
    """Print the table (or JSON) for ``args.model``; return the exit code."""
    model = load(args)
    system = model.system
    n = min(args.n, system.n_dof)
    modal = modes(system, n)
    pol = poles(system, n, method=args.method)
    title = "complex poles omega* = omega_r* + i omega_i* (paper eq. 2-8, 2-24; " + pol.method + " path)"
    return emit(args, model, modal, pol, title=title)
