"""Every public module, class and function of febeam has a docstring, and every
public function documents each of its parameters (numpydoc ``Parameters``)."""

from __future__ import annotations

import importlib
import inspect
import pkgutil

import pytest

import febeam


def _modules():
    for info in pkgutil.walk_packages(febeam.__path__, "febeam."):
        if info.name.endswith("__main__"):
            continue
        yield importlib.import_module(info.name)


MODULES = list(_modules())


def _public_members(module):
    for name, obj in vars(module).items():
        if name.startswith("_") or getattr(obj, "__module__", None) != module.__name__:
            continue
        if inspect.isfunction(obj) or inspect.isclass(obj):
            yield name, obj


@pytest.mark.parametrize("module", MODULES, ids=lambda m: m.__name__)
def test_module_has_docstring(module):
    assert module.__doc__ and module.__doc__.strip(), module.__name__


@pytest.mark.parametrize("module", MODULES, ids=lambda m: m.__name__)
def test_public_objects_have_docstrings(module):
    missing = [name for name, obj in _public_members(module) if not (obj.__doc__ or "").strip()]
    assert not missing, f"{module.__name__}: no docstring on {missing}"


def _documented_params(doc: str) -> set[str]:
    """Names listed in the numpydoc ``Parameters`` sections of a cleaned docstring."""
    lines = doc.splitlines()
    out: set[str] = set()
    inside = False
    for i, line in enumerate(lines):
        header = i + 1 < len(lines) and lines[i + 1].strip() and set(lines[i + 1].strip()) == {"-"}
        if header:
            inside = line.strip() in ("Parameters", "Other Parameters")
            continue
        if inside and line and not line[0].isspace() and set(line.strip()) != {"-"}:
            for part in line.split(":")[0].split(","):
                out.add(part.strip().lstrip("*"))
    return out


@pytest.mark.parametrize("module", MODULES, ids=lambda m: m.__name__)
def test_public_function_parameters_documented(module):
    """Functions with a ``Parameters`` section list every argument in it."""
    problems = []
    for name, obj in _public_members(module):
        if not inspect.isfunction(obj):
            continue
        doc = obj.__doc__ or ""
        if "Parameters\n" not in doc.replace("\r", ""):
            continue
        params = [p for p in inspect.signature(obj).parameters if p not in ("self", "cls")]
        documented = _documented_params(inspect.cleandoc(doc))
        undocumented = [p for p in params if p not in documented and p not in ("args", "kwargs")]
        if undocumented:
            problems.append(f"{name}: {undocumented}")
    assert not problems, f"{module.__name__}: parameters missing from the docstring: {problems}"
