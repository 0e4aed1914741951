"""``python -m validation [--quick] [--out DIR] [--only NAME]``."""

import argparse
import sys

from . import SCRIPTS, run_all


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m validation", description=__doc__)
    p.add_argument("--quick", action="store_true", help="CI's fast subset (coarser grids)")
    p.add_argument("--out", metavar="DIR", help="output folder (default validation/out)")
    p.add_argument("--only", action="append", choices=SCRIPTS, help="run only this script (repeatable)")
    a = p.parse_args(argv)
    return run_all(out=a.out, quick=a.quick, only=a.only)


if __name__ == "__main__":
    sys.exit(main())
