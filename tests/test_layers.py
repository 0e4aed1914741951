"""The folders' one-way data flow: models and analyses never import the presentation or the CLI."""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "febeam"
#: Folders upstream of the presentation (viz) and the command line (cli), in the order data flows.
UPSTREAM = ("model", "modal", "identify", "excitation", "numerics", "transient", "frequency", "measurement",
            "experiment", "io")
DOWNSTREAM = ("viz", "cli")


def _imported(path: Path) -> set[str]:
    """The febeam subpackages a module imports (relative or absolute, at any depth of the code)."""
    tree = ast.parse(path.read_text(), filename=str(path))
    depth = len(path.relative_to(PACKAGE).parts) - 1  # folders below febeam/
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                if node.level - 1 < depth:  # stays inside its own folder
                    continue
                base = node.module or ""
                heads = [base.split(".")[0]] if base else [a.name for a in node.names]
            elif (node.module or "").startswith("febeam."):
                heads = [node.module.split(".")[1]]
            else:
                continue
            names.update(heads)
        elif isinstance(node, ast.Import):
            names.update(a.name.split(".")[1] for a in node.names if a.name.startswith("febeam."))
    return names


@pytest.mark.parametrize("folder", UPSTREAM)
def test_folder_imports_no_presentation_or_cli(folder):
    bad = {str(p.relative_to(PACKAGE)): sorted(_imported(p) & set(DOWNSTREAM))
           for p in sorted((PACKAGE / folder).rglob("*.py"))}
    assert {k: v for k, v in bad.items() if v} == {}


def test_the_scan_sees_a_relative_import_of_the_presentation(tmp_path, monkeypatch):
    # the check itself can fail: a module two levels down importing ..viz is caught
    probe = PACKAGE / "experiment" / "_probe_layers.py"
    probe.write_text("from ..viz.shapes import node_positions\n")
    try:
        assert _imported(probe) == {"viz"}
    finally:
        probe.unlink()
