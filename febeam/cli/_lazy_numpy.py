"""Numpy submodules that the ``febeam`` command loads only when something uses them.

Every scipy subpackage imports ``scipy._lib._array_api``, whose copy of the numpy namespace
(``scipy._lib.array_api_compat.numpy``) asks ``hasattr(numpy, name)`` for every name numpy
lists; numpy answers that for a submodule by importing it.  So ``import scipy.linalg`` also
imports ``numpy.f2py`` (the Fortran wrapper generator), ``numpy.testing`` (and unittest),
``numpy.polynomial`` and ``numpy.ctypeslib``: about half the time of ``scipy._lib._util`` and a
quarter to a third of what scipy's sparse eigensolvers take to import after numpy
(``validation/benchmarks/import_cost.py`` measures it), for modules that no febeam command uses.

:func:`defer` binds each of them on numpy, before scipy is imported, as a module whose code
runs on its first attribute access (the standard library's :class:`importlib.util.LazyLoader`):
scipy's copy then holds the module object without running it, and
``numpy.testing.assert_allclose``, ``import numpy.polynomial`` or
``from numpy.f2py import run_main`` load the real module on the spot.  Only the command line
calls it: ``import febeam`` leaves numpy as it is.  ``numpy.ma`` is not deferred: numpy's own
``np.unique`` uses it, and a lazy module is not safe to load from two threads at once before
Python 3.12.
"""

from __future__ import annotations

import importlib.util
import sys

#: The numpy submodules deferred: imported by scipy's namespace copy, used by no febeam command.
DEFERRED = ("f2py", "testing", "polynomial", "ctypeslib")


def defer(names: tuple[str, ...] = DEFERRED) -> tuple[str, ...]:
    """Bind the numpy submodules ``names`` as lazily loaded modules, while scipy has not copied numpy yet.

    Parameters
    ----------
    names : tuple of str
        Submodules of numpy (``"testing"`` for ``numpy.testing``).

    Returns
    -------
    tuple of str
        The submodules made lazy: none once scipy's array-API layer is imported (its copy already
        loaded them, nothing is gained), and none already imported.
    """
    if "scipy._lib._array_api" in sys.modules:
        return ()
    import numpy

    done = []
    for name in names:
        full = f"numpy.{name}"
        if full in sys.modules or name in vars(numpy):
            continue
        spec = importlib.util.find_spec(full)
        if spec is None or spec.loader is None:
            continue
        spec.loader = importlib.util.LazyLoader(spec.loader)
        module = importlib.util.module_from_spec(spec)
        sys.modules[full] = module
        spec.loader.exec_module(module)  # records the module; its code runs on first attribute access
        setattr(numpy, name, module)  # what a completed ``import numpy.<name>`` binds
        done.append(name)
    return tuple(done)
