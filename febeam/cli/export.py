"""``febeam export MODEL``: the beam's mode shapes as a ParaView .vtu file."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..errors import FebeamError
from ._common import add_model_arg, load, positive_int

HELP = "write the model's mode shapes for ParaView (.vtu, VTK line cells, one point-data array per mode)"


def add_args(parser: argparse.ArgumentParser) -> None:
    """Declare the options of this subcommand on ``parser``."""
    add_model_arg(parser)
    parser.add_argument("-o", "--output", metavar="PATH", help="output .vtu file (default: <model name>_modes.vtu)")
    parser.add_argument("-n", "--modes", metavar="N", type=positive_int, default=6, help="number of modes (default 6)")
    parser.add_argument("--force", action="store_true", help="overwrite an existing file")


def run(args: argparse.Namespace) -> int:
    """Write the mode shapes of ``args.model`` for ParaView; return the exit code."""
    from ..modal import modes
    from ..viz.export import write_modes_vtu

    model = load(args)
    path = Path(args.output) if args.output else Path(f"{model.name}_modes.vtu")
    if path.suffix != ".vtu":
        raise FebeamError(f"--output must end in .vtu, got {str(path)!r}")
    if path.exists() and not args.force:
        raise FebeamError(f"{path} exists; pass --force to overwrite it")
    n_max = model.system.n_dof
    if args.modes > n_max:
        raise FebeamError(f"--modes must be at most {n_max} (the number of free DOFs of {model.name!r}), "
                          f"got {args.modes}")
    modal = modes(model.system, args.modes)
    write_modes_vtu(model.system, modal, path)
    print(f"wrote {modal.n_modes} mode shapes of {model.name} to {path}")
    for j, w in enumerate(modal.omega, start=1):
        print(f"  mode_{j}: omega = {w:.6g} rad/s ({w / 6.283185307179586:.5g} Hz)")
    return 0
