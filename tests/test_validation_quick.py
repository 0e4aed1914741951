"""The validation scripts' fast subset: every checked row agrees with the paper or is explained."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import validation  # noqa: E402
from febeam.cli.main import main  # noqa: E402


@pytest.mark.parametrize("name", validation.SCRIPTS)
def test_script_numbers(name):
    import importlib

    mod = importlib.import_module(f"validation.{name}")
    rows = mod.rows(mod.compute(quick=True))
    assert [r.quantity for r in rows if r.verdict == "DIFFERS"] == []


def test_febeam_validate_writes_reports(tmp_path, capsys):
    assert main(["validate", "--quick", "--out", str(tmp_path), "--only", "fig3_3_envelope"]) == 0
    assert (tmp_path / "fig3_3_envelope.png").stat().st_size > 1000
    text = (tmp_path / "fig3_3_envelope.md").read_text()
    assert "| X_max, Hilbert envelope [mm] |" in text and "agrees" in text
    assert "4/4 agree" in capsys.readouterr().out
