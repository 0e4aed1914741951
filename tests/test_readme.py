"""Every Python example in the README runs, and the newcomer commands name files that exist."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
BLOCKS = re.findall(r"```python\n(.*?)```", README, flags=re.S)


@pytest.mark.parametrize("code", BLOCKS, ids=[f"block{i}" for i in range(len(BLOCKS))])
def test_readme_python_examples_run(code, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    exec(compile(code, "README.md", "exec"), {"__name__": "readme"})


def test_first_screen_commands():
    first_screen = README[: README.index("---")]
    commands = re.findall(r"```bash\n(.*?)```", first_screen, flags=re.S)
    assert len(commands) == 2
    assert "febeam run models/acrylic.toml" in commands[0]
    assert "pytest" in commands[1]
    assert (ROOT / "models" / "acrylic.toml").exists()
    ci = (ROOT / ".ci" / "run").read_text()
    assert "pip install --quiet -e '.[test]'" in ci and 'pytest -m "not slow"' in ci


def test_readme_figure_exists():
    for path in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", README):
        assert (ROOT / path).exists(), path
