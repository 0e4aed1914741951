"""Packages whose public names load on first use (PEP 562 module ``__getattr__`` and ``__dir__``)."""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterable, Mapping
from typing import Any


def lazy_names(namespace: dict[str, Any], names: Mapping[str, str],
               submodules: Iterable[str] = ()) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """The module ``__getattr__`` and ``__dir__`` of a package whose names are imported on first access.

    Parameters
    ----------
    namespace : dict
        The package's ``globals()``; a name, once loaded, is stored there, so that later look-ups are
        plain attribute reads.
    names : mapping of str to str
        Public name -> the module that defines it, relative to the package (``".model.beam"``).
    submodules : iterable of str
        Modules of the package reachable as attributes without an explicit import.

    Returns
    -------
    __getattr__, __dir__ : callable
        To be bound to those names in the package.
    """
    package = namespace["__name__"]
    submodules = tuple(submodules)

    def __getattr__(name: str) -> Any:
        """Load a public name or a module of the package on first access (PEP 562)."""
        if name in names:
            value = getattr(importlib.import_module(names[name], package), name)
        elif name in submodules:
            value = importlib.import_module(f".{name}", package)
        else:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        namespace[name] = value
        return value

    def __dir__() -> list[str]:
        """The names of the package, loaded or not."""
        return sorted(set(namespace) | set(namespace.get("__all__", ())) | set(names) | set(submodules))

    return __getattr__, __dir__
