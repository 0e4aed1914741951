"""Entry point of the ``febeam`` command.

Each subcommand is a module ``febeam.cli.<name>`` with ``HELP`` (one line),
``add_args(parser)`` and ``run(args) -> int``.  Errors a user can fix (a bad
model file, an invalid option: a :class:`~febeam.errors.FebeamError`, an
argparse error, a missing or unreadable file, a full disk or read-only mount
(:data:`USER_ERRNOS`), a damaged zip archive, running out of memory) print one
line on stderr and exit with code 2; no traceback.  Any other exception is a bug in febeam and keeps
its traceback.  A closed stdout (``febeam ... | head``) ends the command
quietly with exit code 141 (128 + SIGPIPE, as a shell reports it).
"""

from __future__ import annotations

import argparse
import importlib
import errno
import gc
import os
import re
import signal
import sys
import threading
import warnings

from ..errors import FebeamError
from ..threads import short_idle_spin
from ._lazy_numpy import defer as defer_numpy_submodules

#: Exit code when stdout was closed by the reader: 128 + SIGPIPE (13).
BROKEN_PIPE = 141

#: A negative number as float() reads it: -1, -1.5, -.5, -1e-4, -1.5E+3, -inf.
_NEGATIVE_NUMBER = re.compile(r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-inf(inity)?$", re.IGNORECASE)

#: OS errors that are the environment's or the user's to fix (a full disk, a read-only mount, a path through a
#: file, a missing folder, no permission); any other OSError keeps its traceback.
USER_ERRNOS = frozenset({errno.ENOSPC, errno.EROFS, errno.EDQUOT, errno.ENOTDIR, errno.EISDIR, errno.EEXIST,
                         errno.ENOENT, errno.EACCES, errno.EPERM, errno.ENAMETOOLONG, errno.EFBIG, errno.ELOOP})

#: OSError subclasses that are the user's to fix whatever their errno (febeam raises some without one).
USER_OSERRORS = (FileNotFoundError, FileExistsError, IsADirectoryError, NotADirectoryError, PermissionError)

SUBCOMMANDS = ("modes", "poles", "simulate", "sweep", "qeff", "run", "design", "validate", "export", "identify", "study")


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        # argparse takes "-1e-4" for an option (its own pattern knows only -1 and -1.5): a negative number in
        # any float notation is a value, which the option's own check then accepts or refuses by name
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message: str) -> None:  # argparse's own errors: one line, exit 2
        raise _UsageError(f"{self.prog}: {message}")


class _UsageError(Exception):
    pass


def _subcommand_modules(names=SUBCOMMANDS):
    for name in names:
        try:
            yield name, importlib.import_module(f"febeam.cli.{name.replace('-', '_')}")
        except ModuleNotFoundError as exc:
            if exc.name != f"febeam.cli.{name.replace('-', '_')}":
                raise


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser: with only the subcommand ``argv`` names, else with every available one.

    Parameters
    ----------
    argv : list of str, optional
        The command line to be parsed (default: none, every subcommand).  When its first positional word is a subcommand, only that
        subcommand's module is imported (a command pays only for its own imports); otherwise (``--help``,
        a misspelt command) every subcommand is registered, so that help and errors list them all.
    """
    from .. import __version__

    parser = _Parser(prog="febeam", description="Finite-element modal and transient analysis of beams "
                     "under complex-frequency excitation (SI units, rad/s).")
    parser.add_argument("--version", action="version", version=f"febeam {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, module in _subcommand_modules(_named_subcommand(argv) or SUBCOMMANDS):
        p = sub.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_args(p)
        p.set_defaults(_run=module.run)
    return parser


class Terminated(BaseException):
    """SIGTERM arrived: unwound like Ctrl-C, so every temporary file is removed on the way out."""


def _on_sigterm(signum, frame) -> None:
    raise Terminated


def _named_subcommand(argv: list[str] | None) -> tuple[str, ...]:
    """The subcommand ``argv`` names, as a 1-tuple; empty when it names none (the top level has no valued options)."""
    first = next((w for w in argv or () if not w.startswith("-")), None)
    return (first,) if first in SUBCOMMANDS else ()


def main(argv: list[str] | None = None) -> int:
    """Run the command line with ``argv`` (default: ``sys.argv[1:]``); return the exit code.

    Called without ``argv`` (the ``febeam`` command, ``python -m febeam``), the process ends when it
    returns: the objects alive then are frozen (:func:`gc.freeze`) so that the interpreter's shutdown
    does not walk them all in its garbage collections (0.2-1.5 s after ``febeam run``, most of
    the cost of the run's last second, measured); every file is closed by then.
    """
    previous = None
    if threading.current_thread() is threading.main_thread():
        previous = signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        try:
            return _run(argv)
        finally:
            sys.stdout.flush()  # a reader that has gone away shows up here at the latest (also after --help)
    except BrokenPipeError:
        _silence_stdout()
        return BROKEN_PIPE
    except Terminated:
        print("febeam: terminated", file=sys.stderr)
        return 128 + signal.SIGTERM
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
        if argv is None:
            gc.freeze()


def _run(argv: list[str] | None) -> int:
    short_idle_spin()  # before numpy loads its OpenBLAS
    defer_numpy_submodules()  # before a subcommand's module imports scipy
    parser = build_parser(sys.argv[1:] if argv is None else argv)
    try:
        args = parser.parse_args(argv)
    except _UsageError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    if not getattr(args, "command", None):
        parser.print_help(sys.stderr)
        return 2
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("default")
            warnings.showwarning = _show_warning
            return int(args._run(args) or 0)
    except FebeamError as exc:
        print(f"febeam {args.command}: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except OSError as exc:
        if exc.errno not in USER_ERRNOS and not isinstance(exc, USER_OSERRORS):
            raise
        print(f"febeam {args.command}: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except MemoryError as exc:
        print(f"febeam {args.command}: error: out of memory{f' ({_one_line(exc)})' if str(exc) else ''}; ask for "
              "less (a shorter --duration, a larger --dt, a coarser grid)", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"febeam {args.command}: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:
        if not _is_bad_zip(exc):
            raise
        print(f"febeam {args.command}: error: {_one_line(exc)}", file=sys.stderr)
        return 2


def _is_bad_zip(exc: BaseException) -> bool:
    """Whether ``exc`` is a damaged zip archive (:class:`zipfile.BadZipFile`), a user's error.

    Asked of :mod:`sys.modules` rather than imported: a command that never loaded :mod:`zipfile` (a run
    loads it only to write its time series) cannot have raised one, and its start need not load it.
    """
    zipfile = sys.modules.get("zipfile")
    return zipfile is not None and isinstance(exc, zipfile.BadZipFile)


def _silence_stdout() -> None:
    """Point stdout at /dev/null, so that the interpreter's last flush of what is still buffered is quiet."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # replaced by an object without a descriptor (a test's capture)
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, fd)
    os.close(devnull)


def _one_line(exc: BaseException) -> str:
    text = str(exc) or type(exc).__name__
    if isinstance(exc, FileNotFoundError) and exc.filename:
        text = f"no such file: {exc.filename}"
    elif isinstance(exc, OSError) and exc.strerror:
        names = " -> ".join(str(f) for f in (exc.filename, exc.filename2) if f is not None)
        text = f"{names}: {exc.strerror}" if names else exc.strerror
    return " ".join(text.split())


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    print(f"warning: {_one_line(message) if isinstance(message, BaseException) else message}", file=sys.stderr)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
