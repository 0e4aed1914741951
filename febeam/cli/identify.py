"""``febeam identify FILE...``: natural frequencies and damping ratios from impact tests.

Each FILE is one test: a UFF58 file (``.uff``/``.unv``) holding an FRF, or the
force and response time records of one or more hits (averaged into H1 or H2),
or a febeam time series (``.csv``/``.npz`` with columns t, load and one
response).  Poles come from an LSCF stabilisation diagram, each refined by a
local modal fit that gives its standard errors
(:mod:`febeam.identify.impact`).  With several tests the mean and sample
standard deviation of each mode are printed, as the paper's Tables 3 and 6;
``--write-model MODEL`` puts them into the model file's ``[measured]`` table
and changes nothing else in the file.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

import numpy as np

from ..errors import AnalysisError
from ..frequency.estimators import frf_estimate
from ..identify import impact
from ._common import add_json_arg, format_table, positive_int, print_json
from ._time_records import is_uff, read_time_records, uff_time_records
from .qeff import _window_arg

HELP = "identify omega_n and zeta of the modes of impact tests (UFF58 FRFs or time records, or CSV/npz)"
PLOT_SUFFIXES = (".png", ".pdf", ".svg")
MIN_ORDER = 4  # the lowest highest LSCF order: orders 2 and 4, one stability comparison


def _order_arg(text: str) -> int:
    """argparse type of --max-order: an integer >= MIN_ORDER."""
    try:
        v = int(text)
    except ValueError:
        v = 0
    if v < MIN_ORDER:
        raise argparse.ArgumentTypeError(f"must be an integer >= {MIN_ORDER} (LSCF orders 2, 4, ...), got {text!r}")
    return v


def add_args(parser: argparse.ArgumentParser) -> None:
    """Declare the options of this subcommand on ``parser``."""
    parser.add_argument("files", nargs="+", metavar="FILE", help="one test per file: .uff/.unv (FRF, or force and "
                        "response time records of repeated hits) or .csv/.npz (t, load, response)")
    parser.add_argument("--band", type=_window_arg, metavar="LOW:HIGH", help="frequency band to fit [rad/s] "
                        "(default: all positive frequencies; a band round the modes of interest fits best)")
    parser.add_argument("--max-order", type=_order_arg, default=40, help="highest LSCF model order (default 40)")
    parser.add_argument("--modes", type=positive_int, help="keep this many modes, the largest peaks (default all "
                        "stable poles)")
    parser.add_argument("--estimator", choices=("H1", "H2"), default="H1",
                        help="FRF estimator for time records (default H1: noise on the response)")
    parser.add_argument("--response", help="response column of a .csv/.npz (default: the only one besides t, load "
                        "and target_* columns)")
    parser.add_argument("--function", type=positive_int, default=1,
                        help="which FRF of a UFF file holding several (1-based, default 1)")
    parser.add_argument("--stabilisation", action="store_true", help="print the stabilisation diagram of each test")
    parser.add_argument("--plot", metavar="PNG", help="draw the first test's stabilisation diagram to PNG")
    parser.add_argument("--write-model", metavar="MODEL", help="write the mode nearest the model's FE mode --mode "
                        "into MODEL's [measured] table (only that table is changed)")
    parser.add_argument("--mode", type=positive_int, help="elastic mode number for --write-model (default: the "
                        "model's [measured] mode, else 1)")
    add_json_arg(parser)


def read_test(path: str | os.PathLike, *, estimator: str = "H1", function: int = 1,
              response: str | None = None) -> tuple[np.ndarray, np.ndarray, str]:
    """The FRF of one test file.

    Parameters
    ----------
    path : path-like
        ``.uff``/``.unv`` or ``.csv``/``.npz``.
    estimator : {"H1", "H2"}
        Estimator for time records.
    function : int
        1-based index among the FRFs of a UFF file.
    response : str, optional
        Response column of a .csv/.npz.

    Returns
    -------
    omega : ndarray, shape (n_freq,)
        Frequencies [rad/s].
    H : ndarray, complex, shape (n_freq,)
        FRF (SI units).
    what : str
        One line saying what was read.
    """
    path = Path(path)
    if is_uff(path):
        from ..io import uff

        funcs = uff.read_uff(path)
        frfs = [f for f in funcs if f.kind == "frf"]
        if frfs:
            if function > len(frfs):
                raise AnalysisError(f"--function {function}: {path} holds {len(frfs)} FRF(s), so 1..{len(frfs)}")
            f = frfs[function - 1]
            conv = f" ({f.conversion})" if f.conversion else ""
            return f.abscissa, f.values, f"FRF {f.name!r} [{f.unit}], node {f.node} / ref {f.ref_node}{conv}"
        recs = uff_time_records(path, funcs, response)
    else:
        recs = read_time_records(path, response=response)
    t, forces, responses = recs.t, recs.loads, recs.responses
    try:
        est = frf_estimate(t, forces, responses, estimator=estimator)
    except AnalysisError as exc:  # e.g. a non-uniform time column: name the file, as the readers do
        raise AnalysisError(f"{path}: {exc}") from None
    return (est.omega, est.H, f"{estimator} of {est.n_records} hit(s), {t.size} samples, "
            f"dt = {t[1] - t[0]:g} s")


def _nearest(modes, target: float):
    return min(modes, key=lambda m: abs(m.omega_n - target))


def run(args: argparse.Namespace) -> int:
    """Identify the modes of each test file; optionally write the model's [measured]; return the exit code."""
    if args.mode is not None and not args.write_model:
        raise AnalysisError("--mode applies to --write-model only")
    if args.plot and Path(args.plot).suffix.lower() not in PLOT_SUFFIXES:
        raise AnalysisError(f"--plot {args.plot}: the figure file must end in {', '.join(PLOT_SUFFIXES)}")
    results, notes = [], []
    for path in args.files:
        omega, H, what = read_test(path, estimator=args.estimator, function=args.function, response=args.response)
        try:
            res = impact.identify(omega, H, band=args.band, max_order=args.max_order, n_modes=args.modes)
        except AnalysisError as exc:  # the API's max_order and band are --max-order and --band here
            text = str(exc)
            for name in ("max_order ", "band "):
                if text.startswith(name):
                    text = "--" + text.replace("_", "-", 1)
            raise AnalysisError(f"{path}: {text}") from None
        results.append(res)
        notes.append(what)
    if args.plot:
        from ..viz.figures import save_figure
        from ..viz.stabilisation import stabilisation_plot

        omega, H, _ = read_test(args.files[0], estimator=args.estimator, function=args.function,
                                response=args.response)
        save_figure(stabilisation_plot(results[0].stabilisation, omega=omega, H=H,
                                       chosen=[m.omega_n for m in results[0].modes]), args.plot)
    # modes of every test matched to the first test's by frequency
    ref = results[0].modes
    table = [[_nearest(r.modes, m.omega_n) for r in results] for m in ref]
    summaries = [impact.summarise([e.omega_n for e in row], [e.zeta for e in row]) for row in table]
    written = None
    if args.write_model:
        written = _write_model(args, results)
    if args.json:
        print_json({"files": list(args.files), "read": notes,
                    "tests": [[m.as_dict() for m in r.modes] for r in results],
                    "summary": [s.__dict__ for s in summaries], "written": written})
        return 0
    for path, res, what in zip(args.files, results, notes):
        print(f"{path}: {what}")
        if args.stabilisation:
            print(res.stabilisation.text())
        rows = [[j + 1, m.omega_n, m.omega_n_se, m.zeta, m.zeta_se, m.n_stable] for j, m in enumerate(res.modes)]
        print(format_table(["pole", "omega_n [rad/s]", "+-", "zeta", "+-", "stable orders"], rows,
                           ["{}", "{:.6g}", "{:.2g}", "{:.5g}", "{:.2g}", "{}"]))
    if len(results) > 1:
        print(f"over {len(results)} tests (sample standard deviation):")
        rows = [[j + 1, s.omega_n_mean, s.omega_n_sd, s.zeta_mean, s.zeta_sd] for j, s in enumerate(summaries)]
        print(format_table(["pole", "omega_n mean", "sd", "zeta mean", "sd"], rows,
                           ["{}", "{:.6g}", "{:.3g}", "{:.5g}", "{:.3g}"]))
    if written:
        print(f"wrote [measured] mode {written['mode']} of {args.write_model}: omega_n_mean = "
              f"{written['omega_n_mean']:.6g} rad/s, zeta_mean = {written['zeta_mean']:.5g}")
    return 0


def _write_model(args: argparse.Namespace, results) -> dict:
    from ..modal.modes import elastic_frequencies
    from ..model.measured_table import write_measured
    from ..model.modelfile import load_model

    model = load_model(args.write_model)
    mode = args.mode or (model.measured.mode if model.measured is not None else 1)
    w_fe = float(elastic_frequencies(model.system, [mode])[0])
    chosen = [_nearest(r.modes, w_fe) for r in results]
    far = [c for c in chosen if abs(c.omega_n / w_fe - 1) > 0.25]
    if far:
        raise AnalysisError(f"--write-model: no identified pole within 25 % of the model's mode {mode} "
                            f"({w_fe:.6g} rad/s); nearest {far[0].omega_n:.6g} rad/s: check --band or --mode")
    names = ", ".join(Path(p).name for p in args.files)
    write_measured(args.write_model, mode, [c.omega_n for c in chosen], [c.zeta for c in chosen],
                   note=f"febeam identify: {len(chosen)} test(s) ({names})",
                   omega_n_se=[c.omega_n_se for c in chosen], zeta_se=[c.zeta_se for c in chosen])
    s = impact.summarise([c.omega_n for c in chosen], [c.zeta for c in chosen])
    return {"mode": mode, "omega_n_mean": s.omega_n_mean, "zeta_mean": s.zeta_mean,
            "omega_n_sd": s.omega_n_sd, "zeta_sd": s.zeta_sd}
