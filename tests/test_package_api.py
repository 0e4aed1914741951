"""The top-level namespace: re-exports never hide a submodule of the same name."""

import importlib
import pkgutil
import types

import febeam


def test_submodules_stay_reachable_as_attributes():
    for info in pkgutil.iter_modules(febeam.__path__):
        if info.name.startswith("_"):
            continue
        mod = importlib.import_module(f"febeam.{info.name}")
        assert getattr(febeam, info.name) is mod, f"febeam.{info.name} is shadowed by {getattr(febeam, info.name)!r}"


def test_all_names_exist():
    for name in febeam.__all__:
        assert hasattr(febeam, name), name
        assert not isinstance(getattr(febeam, name), types.ModuleType) or name in {"modal", "beam"}
