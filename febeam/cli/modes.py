"""``febeam modes MODEL``: undamped natural frequencies, with each mode's damping and pole."""

from __future__ import annotations

import argparse

from ..modal import modes, poles
from ._common import add_json_arg, add_model_arg, load, positive_int
from ._modal_table import emit

HELP = "natural frequencies [rad/s, Hz], damping ratios, complex poles and effective masses of a model"


def add_args(parser: argparse.ArgumentParser) -> None:
    """Declare the options of this subcommand on ``parser``."""
    add_model_arg(parser)
    parser.add_argument("--n", type=positive_int, default=6, help="number of modes (default 6)")
    add_json_arg(parser)


def run(args: argparse.Namespace) -> int:
    """Print the table (or JSON) for ``args.model``; return the exit code."""
    model = load(args)
    system = model.system
    n = min(args.n, system.n_dof)
    modal = modes(system, n)
    pol = poles(system, min(n, system.n_dof))
    return emit(args, model, modal, pol, title=f"undamped modes ({modal.method} solver)")
