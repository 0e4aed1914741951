"""Pieces shared by the subcommands: the model argument, JSON output, tables.

The model reader (and with it scipy's sparse and dense linear algebra and the modal solvers, which
calibration needs) is imported by :func:`load`, not here: declaring a subcommand's options, and so
``febeam <command> --help``, does not load them.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import ModelError

if TYPE_CHECKING:
    from ..model.modelfile import Model


def add_model_arg(parser: argparse.ArgumentParser) -> None:
    """The positional MODEL argument (a TOML model file)."""
    parser.add_argument("model", metavar="MODEL", help="model file (TOML), e.g. models/acrylic.toml")


def add_json_arg(parser: argparse.ArgumentParser) -> None:
    """The --json flag."""
    parser.add_argument("--json", action="store_true", help="print machine-readable JSON on stdout")


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {text!r}")
    return v


def location_arg(text: str) -> float | str:
    """A location on the command line: a number is a position along the beam [m], other text 'tip' or a DOF label."""
    try:
        return float(text)
    except ValueError:
        return text


def load(args: argparse.Namespace) -> Model:
    """Load the model named on the command line."""
    from ..model.modelfile import load_model

    return load_model(args.model)


def json_ready(obj: Any) -> Any:
    """``obj`` with numpy arrays and scalars turned into lists, floats and ints; non-finite numbers refused."""
    if isinstance(obj, dict):
        return {k: json_ready(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_ready(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return json_ready(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        if not math.isfinite(v):
            raise ModelError(f"refusing to write a non-finite number ({v}) to JSON")
        return v
    if isinstance(obj, np.integer):
        return int(obj)
    return obj


def json_text(obj: Any) -> str:
    """``obj`` as indented JSON text ending in a newline (numpy values converted; NaN refused)."""
    return json.dumps(json_ready(obj), indent=2) + "\n"


def print_json(obj: Any) -> None:
    """Print ``obj`` as JSON on stdout (see :func:`json_text`)."""
    sys.stdout.write(json_text(obj))


def format_table(headers: Sequence[str], rows: Sequence[Sequence[Any]], formats: Sequence[str]) -> str:
    """A plain-text table with right-aligned columns."""
    cells = [[f.format(v) if not isinstance(v, str) else v for f, v in zip(formats, row)] for row in rows]
    widths = [max(len(h), *(len(r[j]) for r in cells)) if cells else len(h) for j, h in enumerate(headers)]
    line = "  ".join(h.rjust(w) for h, w in zip(headers, widths))
    out = [line, "-" * len(line)]
    out += ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in cells]
    return "\n".join(out)
