"""Every public module, class and function of febeam has a docstring; a numpydoc
``Parameters`` section lists exactly the arguments; and every argument is read."""

from __future__ import annotations

import ast
import functools
import importlib
import inspect
import pkgutil
import textwrap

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


# ------------------------------------------------------- keyword arguments
def _callables(module, private=False):
    """Functions, methods and classes (for their constructor) defined in ``module``, by qualified name.

    Public ones (and ``__init__``) by default; with ``private``, every one."""
    shown = (lambda n: True) if private else (lambda n: not n.startswith("_"))
    for name, obj in vars(module).items():
        if not shown(name) or getattr(obj, "__module__", None) != module.__name__:
            continue
        if inspect.isfunction(obj):
            yield name, obj
        elif inspect.isclass(obj):
            yield name, obj  # the class: its docstring's Parameters against its constructor
            for attr, member in vars(obj).items():
                if isinstance(member, (staticmethod, classmethod)):
                    member = member.__func__
                if inspect.isfunction(member) and (shown(attr) or attr == "__init__"):
                    yield f"{name}.{attr}", member


def _parameter_doc_problem(obj) -> str | None:
    """How the ``Parameters`` section of ``obj`` differs from its signature (None: it matches or is absent)."""
    doc = inspect.cleandoc((inspect.getdoc(obj) if inspect.isclass(obj) else obj.__doc__) or "")
    if "Parameters\n" not in doc:
        return None
    try:
        params = [p for p in inspect.signature(obj).parameters.values() if p.name not in ("self", "cls")]
    except (TypeError, ValueError):  # a constructor without an introspectable signature
        return None
    documented = _documented_params(doc)
    variadic = {p.name for p in params if p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD)}
    missing = [p.name for p in params if p.name not in documented and p.name not in variadic]
    absent = sorted(documented - {p.name for p in params})
    if missing or absent:
        return f"undocumented {missing}, documented but not arguments {absent}"
    return None


def _unused_params(func) -> list[str]:
    """Parameters of ``func`` its body never reads.

    An abstract body (docstring, ``...``, ``pass`` or ``raise`` only) reads nothing and is exempt;
    ``**kwargs`` forwarded to another call counts as read.
    """
    func = inspect.unwrap(func)
    try:
        source = textwrap.dedent(inspect.getsource(func))
    except (OSError, TypeError):
        return []
    node = ast.parse(source).body[0]
    if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
        return []
    body = [s for s in node.body if not (isinstance(s, ast.Expr) and isinstance(s.value, ast.Constant))]
    if all(isinstance(s, (ast.Raise, ast.Pass)) for s in body):
        return []
    read = {n.id for s in body for n in ast.walk(s) if isinstance(n, ast.Name)}
    a = node.args
    names = [p.arg for p in a.posonlyargs + a.args + a.kwonlyargs] + [p.arg for p in (a.vararg, a.kwarg) if p]
    return [p for p in names if p not in ("self", "cls") and p not in read]


# Signatures fixed by a protocol the function implements, so some arguments are legitimately ignored.
PROTOCOL_SIGNATURES = {
    ("febeam.cli.main", "_show_warning"): "warnings.showwarning(message, category, filename, lineno, file, line)",
    ("febeam.progress", "Progress.__exit__"): "context manager __exit__(*exc)",
    ("febeam.transient.base", "Timer.__exit__"): "context manager __exit__(*exc)",
    ("febeam.model.system", "RayleighDamping._elastic_ratios"): "DampingLaw._elastic_ratios(omega, mode): "
                                                                 "Rayleigh ratios depend on omega only",
    ("febeam.model.system", "ModalDamping._elastic_ratios"): "DampingLaw._elastic_ratios(omega, mode): "
                                                              "modal ratios depend on the mode number only",
}


@pytest.mark.parametrize("module", MODULES, ids=lambda m: m.__name__)
def test_documented_parameters_are_the_signature(module):
    """A ``Parameters`` section lists exactly the arguments: none missing, none that do not exist."""
    problems = {name: _parameter_doc_problem(obj) for name, obj in _callables(module)}
    problems = {name: p for name, p in problems.items() if p}
    assert not problems, f"{module.__name__}: {problems}"


@pytest.mark.parametrize("module", MODULES, ids=lambda m: m.__name__)
def test_every_parameter_is_read(module):
    """A parameter the body never reads is a defect: the caller's value is silently ignored.
    Private helpers too; only the protocol signatures listed above are exempt."""
    problems = {}
    for name, obj in _callables(module, private=True):
        if not inspect.isclass(obj) and (module.__name__, name) not in PROTOCOL_SIGNATURES:
            unused = _unused_params(obj)
            if unused:
                problems[name] = unused
    assert not problems, f"{module.__name__}: parameters never read: {problems}"


def test_protocol_exemptions_are_still_needed():
    """Each exemption names a function that exists and does ignore an argument."""
    for module_name, qualname in PROTOCOL_SIGNATURES:
        obj = functools.reduce(getattr, qualname.split("."), importlib.import_module(module_name))
        assert _unused_params(obj), f"{module_name}.{qualname}"


# The checks themselves, on functions written to pass or fail them.
def _reads_all(a, b=1, *args, c, **kwargs):
    """Sum.

    Parameters
    ----------
    a, b : float
        Terms.
    c : float
        Third term.
    """
    return a + b + c + len(args) + len(kwargs)


def _ignores_b(a, b=1):
    """Ignores b.

    Parameters
    ----------
    a : float
        Term.
    d : float
        Not an argument.
    """
    return a


def _abstract(a):
    """Implementers override this."""
    raise NotImplementedError


def test_the_checks_catch_what_they_are_for():
    assert _unused_params(_reads_all) == [] and _parameter_doc_problem(_reads_all) is None
    assert _unused_params(_ignores_b) == ["b"]
    assert _parameter_doc_problem(_ignores_b) == "undocumented ['b'], documented but not arguments ['d']"
    assert _unused_params(_abstract) == []


def test_every_source_file_compiles_without_a_warning():
    # an invalid escape in a docstring ('\m' of a mathtext example) warns on every compile, which users see
    # whenever no bytecode is cached
    import warnings
    from pathlib import Path

    for path in sorted(Path(febeam.__file__).parent.rglob("*.py")):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            compile(path.read_text(encoding="utf-8"), str(path), "exec")
