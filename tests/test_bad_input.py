"""Bad and hostile input, as a new user would type it: every case ends in exit code 2 and one line naming
the argument or file.

Each case runs the command line in-process (``main([...])``); the model files are the repository's own
with one field changed.  A case passes when the exit code is 2, stderr is exactly one line (no traceback,
no warning noise), and that line names what was wrong (the expected words, case-insensitive).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import febeam as fb
from febeam.frequency.sweep import grid as sweep_grid
from febeam.io.records import Record, write_record
from febeam.cli.main import main
from febeam.errors import FebeamError

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "models"
SDOF = (MODELS / "sdof.toml").read_text()
ACRYLIC = (MODELS / "acrylic.toml").read_text()
TWO_DOF = (MODELS / "two_dof.toml").read_text()


def _sub(text: str, old: str, new: str) -> str:
    """``text`` with the one line matching regex ``old`` replaced by ``new``."""
    out, n = re.subn(old, new, text, count=1, flags=re.MULTILINE)
    assert n == 1, f"pattern {old!r} not found"
    return out


def _chain(**fields) -> str:
    lines = ['[model]', 'name = "c"', '[chain]']
    base = {"m": "[1.0]", "k": "[1.0e4]", "c": "[10.0]"}
    base.update(fields)
    lines += [f"{k} = {v}" for k, v in base.items() if v is not None]
    return "\n".join(lines) + "\n"


def _beam(line: str, value: str) -> str:
    return _sub(ACRYLIC, rf"^{line} = .*$", f"{line} = {value}")


def _sdof(line: str, value: str, text: str = SDOF) -> str:
    return _sub(text, rf"^{line} = .*$", f"{line} = {value}")


# (id, model text or bytes, words the message must hold)
MODEL_CASES = [
    ("toml-unclosed", "x = [1, 2\n", ["not valid TOML"]),
    ("toml-garbage", "[[[\n", ["not valid TOML"]),
    ("non-utf8", b'[model]\nname = "\xff\xfe"\n', ["not UTF-8", "line 2"]),
    ("nested-100000", "a = " + "[" * 100_000 + "]" * 100_000 + "\n", ["nested too deeply"]),
    ("empty-file", "", ["[model]"]),
    ("no-model-table", "[chain]\nm = [1.0]\nk = [1.0]\n", ["[model]"]),
    ("no-name", "[model]\n[chain]\nm = [1.0]\nk = [1.0]\n", ["name"]),
    ("name-not-string", "[model]\nname = 3\n[chain]\nm = [1.0]\nk = [1.0]\n", ["name"]),
    ("name-escapes", _sub(SDOF, r'^name = "sdof"$', 'name = "../../escaped"'), ["name", "../../escaped"]),
    ("name-dotdot", _sub(SDOF, r'^name = "sdof"$', 'name = ".."'), ["name"]),
    ("name-slash", _sub(SDOF, r'^name = "sdof"$', 'name = "/etc/x"'), ["name"]),
    ("name-backslash", _sub(SDOF, r'^name = "sdof"$', 'name = "a\\\\b"'), ["name"]),
    ("unknown-table", SDOF + "\n[bogus]\nx = 1\n", ["bogus"]),
    ("beam-and-chain", ACRYLIC + "\n[chain]\nm = [1.0]\nk = [1.0]\n", ["[beam]", "[chain]"]),
    ("neither-beam-nor-chain", '[model]\nname = "x"\n', ["[beam]", "[chain]"]),
    ("chain-m-empty", _chain(m="[]", k="[]", c=None), ["m"]),
    ("chain-m-negative", _chain(m="[-1.0]"), ["m[0]"]),
    ("chain-m-zero", _chain(m="[0.0]"), ["m[0]"]),
    ("chain-m-1e300", _chain(m="[1e300]"), ["m[0]", "1e+300"]),
    ("chain-m-2e-300", _chain(m="[2e-300, 0.5]", k="[600.0, 3000.0]", c="[4.0, 0.4]"), ["m[0]"]),
    ("chain-m-nan", _chain(m="[nan]"), ["m[0]"]),
    ("chain-m-inf", _chain(m="[inf]"), ["m[0]"]),
    ("chain-m-string", _chain(m='["a"]'), ["m[0]"]),
    ("chain-m-bool", _chain(m="[true]"), ["m[0]"]),
    ("chain-m-not-list", _chain(m="1.0"), ["m"]),
    ("chain-k-zero", _chain(k="[0.0]"), ["k[0]"]),
    ("chain-k-1e300", _chain(k="[1e300]"), ["k[0]"]),
    ("chain-k-length", _chain(k="[1.0, 2.0]"), ["k"]),
    ("chain-c-negative", _chain(c="[-1.0]"), ["c[0]"]),
    ("chain-c-1e308", _chain(c="[1e308]"), ["c[0]"]),
    ("chain-c-length", _chain(c="[1.0, 2.0]"), ["c"]),
    ("chain-labels-dup", _chain(m="[1.0, 1.0]", k="[1.0, 1.0]", c=None, labels='["a", "a"]'), ["labels"]),
    ("chain-unknown-key", _chain(spring="[1.0]"), ["spring"]),
    ("beam-length-zero", _beam("length", "0.0"), ["length"]),
    ("beam-length-negative", _beam("length", "-0.13"), ["length"]),
    ("beam-length-1e-300", _beam("length", "1e-300"), ["length"]),
    ("beam-length-1.3e299", _beam("length", "1.3e299"), ["length"]),
    ("beam-length-nan", _beam("length", "nan"), ["length"]),
    ("beam-length-string", _beam("length", '"long"'), ["length"]),
    ("beam-E-zero", _beam("E", "0.0"), ["E"]),
    ("beam-E-inf", _beam("E", "inf"), ["E"]),
    ("beam-rho-1.2e-297", _beam("rho", "1.2e-297"), ["rho"]),
    ("beam-rho-negative", _beam("rho", "-1180.0"), ["rho"]),
    ("beam-width-zero", _beam("width", "0.0"), ["width"]),
    ("beam-thickness-negative", _beam("thickness", "-1e-3"), ["thickness"]),
    ("beam-n-elements-zero", _beam("n_elements", "0"), ["n_elements"]),
    ("beam-n-elements-float", _beam("n_elements", "1e7"), ["n_elements"]),
    ("beam-n-elements-huge", _beam("n_elements", "10000000000"), ["n_elements", "memory"]),
    ("beam-n-elements-string", _beam("n_elements", '"40"'), ["n_elements"]),
    ("beam-supports-one", _beam("supports", '["clamped"]'), ["supports"]),
    ("beam-supports-unknown", _beam("supports", '["clamped", "glued"]'), ["supports", "glued"]),
    ("beam-mass-unknown", _beam("mass", '"heavy"'), ["mass"]),
    ("beam-unknown-key", _sub(ACRYLIC, r"^poisson = .*$", "colour = 1"), ["colour"]),
    ("calibration-omega-tiny", _sub(ACRYLIC, r'^omega = "measured"$', "omega = 1e-300"), ["[calibration]", "omega"]),
    ("calibration-omega-negative", _sub(ACRYLIC, r'^omega = "measured"$', "omega = -5.0"), ["[calibration]", "omega"]),
    ("calibration-omega-text", _sub(ACRYLIC, r'^omega = "measured"$', 'omega = "fast"'), ["[calibration]", "omega"]),
    ("calibration-mode-500", _sub(ACRYLIC, r"^mode = 1\n(?=omega = )", "mode = 500\n"), ["[calibration]", "mode"]),
    ("calibration-parameter", _sub(ACRYLIC, r'^parameter = "E"$', 'parameter = "rho"'), ["parameter"]),
    ("calibration-on-chain", SDOF + '\n[calibration]\nparameter = "E"\n', ["[calibration]"]),
    ("measured-mode-500", _sub(ACRYLIC, r"^mode = 1\n(?=omega_n = )", "mode = 500\n"), ["mode"]),
    ("damping-model-unknown", _sub(ACRYLIC, r'^model = "rayleigh"$', 'model = "viscous"'), ["model"]),
    ("damping-zeta-one", _sub(ACRYLIC, r'^zeta = \["measured", "measured"\]$', "zeta = [1.0, 0.02]"), ["zeta"]),
    ("damping-modes-dup", _sub(ACRYLIC, r"^modes = \[1, 2\]$", "modes = [1, 1]"), ["modes"]),
    ("experiment-dt-negative", _sdof("dt", "-1.0e-4"), ["dt"]),
    ("experiment-duration-zero", _sdof("duration", "0.0"), ["duration"]),
    ("experiment-signal", _sdof("signal", '"square"'), ["signal"]),
    ("experiment-excitation", _sdof("excitation", '"wind"'), ["excitation"]),
    ("experiment-omega0-negative", _sdof("omega0", "-99.87"), ["omega0"]),
    ("experiment-cycles-zero", _sdof("cycles", "0"), ["cycles"]),
    ("experiment-amplitude-nan", _sdof("amplitude", "nan"), ["amplitude"]),
    ("experiment-dof-unknown", _sdof("dof", '"x9"'), ["x9"]),
    ("experiment-output-unknown", _sdof("output", '"x9"'), ["x9"]),
    ("experiment-target-mode-zero", _sdof("target_mode", "0"), ["target_mode"]),
    ("experiment-target-mode-9", _sdof("target_mode", "9"), ["target_mode"]),
    ("experiment-omega-i-text", _sdof("omega_i", '[0.0, "best"]'), ["omega_i"]),
    ("sweep-omega0-two", _sub(SDOF, r"^omega0 = \[10.0, 200.0, 0.1\].*$", "omega0 = [10.0, 200.0]"), ["omega0"]),
    ("sweep-omega0-step-zero", _sub(SDOF, r"^omega0 = \[10.0, 200.0, 0.1\].*$", "omega0 = [10.0, 200.0, 0.0]"),
     ["omega0"]),
    ("sweep-unknown-key", SDOF.replace("amplitude = 1.0                # N", "gain = 2"), ["gain"]),
]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """Recordings and model files shared by the cases, written once."""
    d = tmp_path_factory.mktemp("bad")
    t = np.arange(2000) * 1e-3
    f = np.where(t < 0.2, np.sin(2 * np.pi * 50 * t), 0.0)
    good = Record(t=t, channels={"load": f, "response": 0.5 * f}, omega_i=0.0, signal="burst")
    write_record(d / "good.npz", good)
    np.savez(d / "nan.npz", t=t, load=np.where(t > 0.5, np.nan, f), response=f, omega_i=np.array(0.0))
    np.savez(d / "inf.npz", t=t, load=f, response=np.where(t > 0.5, np.inf, f), omega_i=np.array(0.0))
    np.savez(d / "twod.npz", t=t, load=np.ones((t.size, 2)), response=f, omega_i=np.array(0.0))
    np.savez(d / "nonuniform.npz", t=t ** 1.5, load=f, response=f, omega_i=np.array(0.0))
    np.savez(d / "pickled.npz", t=np.array([object()], dtype=object))
    np.savez(d / "no_t.npz", load=f, response=f)
    np.savez(d / "short.npz", t=t[:1], load=f[:1], response=f[:1], omega_i=np.array(0.0))
    (d / "truncated.npz").write_bytes((d / "good.npz").read_bytes()[:300])
    (d / "random.npz").write_bytes(bytes(range(256)) * 4)
    (d / "empty.csv").write_text("")
    (d / "garbage.csv").write_text("t,load,response\n0,1,a\n1,2,b\n")
    (d / "latin1.csv").write_bytes(b"# model = caf\xe9\nt,load,response\n0,1,1\n0.001,0,0\n")
    (d / "a_file").write_text("not a folder\n")
    (d / "full").mkdir()
    (d / "full" / "old.txt").write_text("x\n")
    for name, text, _ in MODEL_CASES:
        path = d / f"{name}.toml"
        path.write_bytes(text if isinstance(text, bytes) else text.encode())
    return d


def _check(argv, capsys, words):
    rc = main([str(a) for a in argv])
    err = capsys.readouterr().err
    assert rc == 2, f"exit {rc}, stderr {err!r}"
    lines = err.strip("\n").split("\n")
    assert len(lines) == 1, f"more than one line: {err!r}"
    assert "Traceback" not in err
    for w in words:
        assert w.lower() in lines[0].lower(), f"{w!r} not named in {lines[0]!r}"


@pytest.mark.parametrize("name,text,words", MODEL_CASES, ids=[c[0] for c in MODEL_CASES])
def test_model_file(files, capsys, name, text, words):
    path = files / f"{name}.toml"
    _check(["modes", path], capsys, [path.name, *words])


S, A = str(MODELS / "sdof.toml"), str(MODELS / "acrylic.toml")
T2 = str(MODELS / "two_dof.toml")

# (id, argv with {d} for the shared folder, words)
FLAG_CASES = [
    # every subcommand: missing or unreadable model
    ("modes-missing-file", ["modes", "{d}/nope.toml"], ["nope.toml"]),
    ("modes-directory", ["modes", "{d}"], ["{d}"]),
    ("modes-n-zero", ["modes", S, "--n", "0"], ["--n"]),
    ("modes-n-negative", ["modes", S, "--n", "-3"], ["--n"]),
    ("modes-n-text", ["modes", S, "--n", "six"], ["--n"]),
    ("modes-model-is-folder", ["modes", "{d}/full"], ["full"]),
    ("modes-unknown-flag", ["modes", S, "--bogus"], ["--bogus"]),
    ("poles-n-zero", ["poles", S, "--n", "0"], ["--n"]),
    ("poles-method", ["poles", S, "--method", "magic"], ["--method"]),
    ("poles-missing", ["poles", "{d}/nope.toml"], ["nope.toml"]),
    ("no-subcommand-arg", ["simulate"], ["MODEL"]),
    ("unknown-subcommand", ["frobnicate"], ["frobnicate"]),
    # simulate
    ("sim-dt-negative-sci", ["simulate", S, "--dt", "-1e-4"], ["dt", "-0.0001"]),
    ("sim-decimate-beyond-record", ["simulate", S, "--decimate", "99999999999999999999"],
     ["decimate", "99999999999999999999", "at most"]),
    ("sim-duration-beyond-a-record", ["simulate", S, "--duration", "1e100", "--dt", "1e-5"],
     ["duration / dt", "1e+100", "2**53"]),
    ("sim-dt-zero", ["simulate", S, "--dt", "0"], ["dt"]),
    ("sim-dt-nan", ["simulate", S, "--dt", "nan"], ["dt"]),
    ("sim-dt-text", ["simulate", S, "--dt", "fast"], ["--dt"]),
    ("sim-dt-coarse", ["simulate", A, "--dt", "1e-2"], ["--dt", "samples per period"]),
    ("sim-omega0-burst-shorter-than-dt", ["simulate", A, "--omega0", "1e6"], ["--omega0", "samples per period"]),
    ("sim-omega0-negative", ["simulate", A, "--omega0", "-5"], ["omega0"]),
    ("sim-duration-negative", ["simulate", S, "--duration", "-1"], ["duration"]),
    ("sim-duration-1e7", ["simulate", A, "--duration", "1e7"], ["duration", "memory"]),
    ("sim-duration-inf", ["simulate", S, "--duration", "inf"], ["duration"]),
    ("sim-duration-below-dt", ["simulate", S, "--duration", "1e-5"], ["duration"]),
    ("sim-cycles-zero", ["simulate", A, "--cycles", "0"], ["--cycles"]),
    ("sim-cycles-float", ["simulate", A, "--cycles", "2.5"], ["--cycles"]),
    ("sim-omega-i-text", ["simulate", S, "--omega-i", "lots"], ["--omega-i"]),
    ("sim-omega-i-inf", ["simulate", S, "--omega-i", "inf"], ["--omega-i"]),
    ("sim-signal", ["simulate", S, "--signal", "square"], ["--signal"]),
    ("sim-method", ["simulate", S, "--method", "euler"], ["--method"]),
    ("sim-quantity", ["simulate", S, "--quantity", "jerk"], ["--quantity"]),
    ("sim-decimate-zero", ["simulate", S, "--decimate", "0"], ["--decimate", "integer >= 1", "'0'"]),
    ("sim-decimate-float", ["simulate", S, "--decimate", "2.5"], ["--decimate", "integer >= 1"]),
    ("sim-decimate-negative", ["simulate", S, "--decimate", "-3"], ["--decimate", "integer >= 1"]),
    ("sim-force-at-unknown", ["simulate", S, "--force-at", "x7"], ["x7"]),
    ("sim-force-at-outside", ["simulate", A, "--force-at", "5.0"], ["5"]),
    ("sim-output-unknown", ["simulate", S, "--output", "x7"], ["x7"]),
    ("sim-base-and-force", ["simulate", A, "--base", "--force-at", "tip"], ["--force-at"]),
    ("sim-out-suffix", ["simulate", S, "--out", "{d}/x.txt"], ["--out"]),
    ("sim-rerun-suffix", ["simulate", S, "--rerun", "{d}/x.txt"], ["--rerun"]),
    ("sim-xdmf-suffix", ["simulate", A, "--xdmf", "{d}/x.txt"], ["--xdmf"]),
    ("sim-xdmf-lumped", ["simulate", S, "--xdmf", "{d}/x.xdmf"], ["--xdmf"]),
    ("sim-spawn-without-rerun", ["simulate", S, "--spawn"], ["--spawn"]),
    ("sim-out-missing-folder", ["simulate", S, "--out", "{d}/no/such/x.npz"], ["no/such"]),
    ("sim-out-parent-is-file", ["simulate", S, "--out", "{d}/a_file/x.npz"], ["a_file"]),
    ("sim-out-is-folder", ["simulate", S, "--out", "{d}/full.npz/"], ["full.npz"]),
    ("sim-amplitude-inf", ["simulate", S, "--amplitude", "inf"], ["amplitude"]),
    # sweep
    ("sweep-omega-i-two-parts", ["sweep", S, "--omega-i", "0:10"], ["--omega-i"]),
    ("sweep-omega-i-step-zero", ["sweep", S, "--omega-i", "0:10:0"], ["--omega-i"]),
    ("sweep-omega-i-reversed", ["sweep", S, "--omega-i", "10:0:1"], ["--omega-i"]),
    ("sweep-omega-i-text", ["sweep", S, "--omega-i", "a:b:c"], ["--omega-i"]),
    ("sweep-omega-i-too-fine", ["sweep", S, "--omega-i", "0:10:1e-5"], ["omega_i", "memory"]),
    ("sweep-omega0-too-fine", ["sweep", S, "--omega0", "10:200:1e-7"], ["--omega0", "memory"]),
    ("sweep-omega0-no-resonance", ["sweep", S, "--omega0", "0:10:1", "--json"], ["--omega0", "resonance"]),
    ("sweep-omega0-negative-start", ["sweep", S, "--omega0", "-1e2:200:1"], ["omega0"]),
    ("sweep-dt-negative", ["sweep", S, "--dt", "-1e-4"], ["dt"]),
    ("sweep-dt-coarse", ["sweep", S, "--dt", "0.01", "--duration", "20"], ["--dt", "samples per period"]),
    ("sweep-duration-not-whole", ["sweep", S, "--duration", "1.00005"], ["duration"]),
    ("sweep-method", ["sweep", S, "--method", "guess"], ["--method"]),
    ("sweep-bin", ["sweep", S, "--bin", "closest"], ["--bin"]),
    ("sweep-output-unknown", ["sweep", S, "--output", "x5"], ["x5"]),
    ("sweep-force-unknown", ["sweep", S, "--force-at", "x5"], ["x5"]),
    ("sweep-out-parent-is-file", ["sweep", S, "--out", "{d}/a_file/q.csv"], ["a_file"]),
    ("sweep-no-table", ["sweep", str(MODELS / "acrylic.toml")], ["--omega-i"]),
    # qeff and recordings
    ("qeff-missing", ["qeff", "{d}/nope.npz"], ["nope.npz"]),
    ("qeff-nan-load", ["qeff", "{d}/nan.npz"], ["nan.npz", "load"]),
    ("qeff-inf-response", ["qeff", "{d}/inf.npz"], ["inf.npz", "response"]),
    ("qeff-2d-load", ["qeff", "{d}/twod.npz"], ["twod.npz", "load", "1-D"]),
    ("qeff-nonuniform", ["qeff", "{d}/nonuniform.npz"], ["nonuniform.npz"]),
    ("qeff-pickled", ["qeff", "{d}/pickled.npz", "--omega-i", "0"], ["pickled.npz"]),
    ("qeff-no-t", ["qeff", "{d}/no_t.npz", "--omega-i", "0"], ["no_t.npz", "t"]),
    ("qeff-short", ["qeff", "{d}/short.npz"], ["short.npz"]),
    ("qeff-truncated", ["qeff", "{d}/truncated.npz", "--omega-i", "0"], ["truncated.npz"]),
    ("qeff-random-bytes", ["qeff", "{d}/random.npz", "--omega-i", "0"], ["random.npz"]),
    ("qeff-empty-csv", ["qeff", "{d}/empty.csv", "--omega-i", "0"], ["empty.csv"]),
    ("qeff-garbage-csv", ["qeff", "{d}/garbage.csv", "--omega-i", "0"], ["garbage.csv"]),
    ("qeff-latin1-csv", ["qeff", "{d}/latin1.csv", "--omega-i", "0"], ["latin1.csv"]),
    ("qeff-directory", ["qeff", "{d}/full", "--omega-i", "0"], ["full"]),
    ("qeff-unknown-suffix", ["qeff", "{d}/a_file", "--omega-i", "0"], ["a_file"]),
    ("qeff-points-huge", ["qeff", "{d}/good.npz", "--points", "100000000"], ["--points", "memory"]),
    ("qeff-points-few", ["qeff", "{d}/good.npz", "--points", "5"], ["--points"]),
    ("qeff-points-negative", ["qeff", "{d}/good.npz", "--points", "-5"], ["--points"]),
    ("qeff-points-text", ["qeff", "{d}/good.npz", "--points", "many"], ["--points"]),
    ("qeff-omega-window-reversed", ["qeff", "{d}/good.npz", "--omega", "500:100"], ["--omega"]),
    ("qeff-omega-window-text", ["qeff", "{d}/good.npz", "--omega", "low:high"], ["--omega"]),
    ("qeff-response-missing", ["qeff", "{d}/good.npz", "--response", "tip"], ["tip"]),
    ("qeff-load-missing", ["qeff", "{d}/good.npz", "--load", "force"], ["force"]),
    ("qeff-window-taper", ["qeff", "{d}/good.npz", "--window", "hann"], ["window"]),
    ("qeff-estimator", ["qeff", "{d}/good.npz", "--estimator", "H3"], ["--estimator"]),
    ("qeff-omega-i-text", ["qeff", "{d}/good.npz", "--omega-i", "x"], ["--omega-i"]),
    # run
    ("run-omega-i-overflow", ["run", S, "--omega-i", "1e4", "--out", "{d}/run_overflow", "--no-figures",
                              "--no-rerun"], ["omega_i", "--omega-i"]),
    ("run-dt-coarse", ["run", A, "--dt", "1e-2", "--out", "{d}/run_dt"], ["dt", "samples per period"]),
    ("run-dt-negative", ["run", A, "--dt", "-1e-4", "--out", "{d}/run_dtn"], ["dt"]),
    ("run-duration-huge", ["run", A, "--duration", "1e7", "--out", "{d}/run_T"], ["duration", "memory"]),
    ("run-modes-zero", ["run", A, "--modes", "0", "--out", "{d}/run_m"], ["modes"]),
    ("run-out-not-empty", ["run", S, "--out", "{d}/full"], ["{d}/full", "--force"]),
    ("run-out-is-file", ["run", S, "--out", "{d}/a_file"], ["a_file", "not a folder"]),
    ("run-rerun-suffix", ["run", S, "--rerun", "{d}/x.txt"], ["--rerun"]),
    ("run-no-experiment", ["run", str(MODELS / "two_dof.toml").replace("two_dof", "two_dof"), "--omega-i", "nan",
                           "--out", "{d}/run_nan"], ["omega_i"]),
    # export, validate, identify
    ("export-suffix", ["export", A, "-o", "{d}/m.txt"], ["--output"]),
    ("export-exists", ["export", A, "-o", "{d}/full/old.txt"], ["old.txt"]),
    ("export-modes-zero", ["export", A, "-n", "0"], ["--modes"]),
    ("export-modes-too-many", ["export", A, "-n", "500", "-o", "{d}/m.vtu"], ["--modes"]),
    ("export-parent-is-file", ["export", A, "-o", "{d}/a_file/m.vtu"], ["a_file"]),
    ("validate-out-not-empty", ["validate", "--out", "{d}/full", "--only", "sdof"], ["{d}/full", "--force"]),
    ("validate-out-is-file", ["validate", "--out", "{d}/a_file", "--only", "sdof"], ["a_file", "not a folder"]),
    ("identify-missing", ["identify", "{d}/nope.uff"], ["nope.uff"]),
    ("identify-band-reversed", ["identify", "{d}/good.npz", "--band", "9:1"], ["--band"]),
    ("identify-max-order-zero", ["identify", "{d}/good.npz", "--max-order", "0"], ["--max-order"]),
    ("identify-nan-record", ["identify", "{d}/nan.npz"], ["nan.npz"]),
]


@pytest.mark.parametrize("name,argv,words", FLAG_CASES, ids=[c[0] for c in FLAG_CASES])
def test_flags_and_recordings(files, capsys, monkeypatch, name, argv, words):
    monkeypatch.chdir(files)
    d = str(files)
    _check([a.replace("{d}", d) for a in argv], capsys, [w.replace("{d}", d) for w in words])


# The public API: a febeam error (one line) that names the argument.
API_CASES = [
    ("modes-of-a-string", lambda: fb.modes("x", 2), ["system"]),
    ("poles-of-a-string", lambda: fb.poles("x"), ["system"]),
    ("load-model-none", lambda: fb.load_model(None), ["path"]),
    ("load-model-int", lambda: fb.load_model(3), ["path"]),
    ("negative-definite-K", lambda: fb.modes(fb.LinearSystem(np.eye(2), -np.eye(2)), 2), ["K", "semi-definite"]),
    ("indefinite-K", lambda: fb.modes(fb.LinearSystem(np.eye(2), np.diag([1.0, -1.0])), 2), ["K"]),
    ("T-overflow", lambda: fb.T(fb.ComplexFrequency(1, 100), -1e4)(np.linspace(0, 1, 5)), ["overflows"]),
    ("time-grid-1e12", lambda: fb.time_grid(1e12, 1e-3), ["duration", "memory"]),
    ("time-grid-dt-negative", lambda: fb.time_grid(1.0, -1e-3), ["dt"]),
    ("time-grid-dt-tiny", lambda: fb.time_grid(1.0, 1e-300), ["dt"]),
    ("beam-n-elements-1e10", lambda: fb.Beam(length=1.0, E=2e11, rho=7800, A=1e-4, I=1e-9,
                                             n_elements=10**10), ["n_elements", "memory"]),
    ("beam-length-1e-300", lambda: fb.Beam(length=1e-300, E=2e11, rho=7800, A=1e-4, I=1e-9), ["length"]),
    ("chain-m-1e300", lambda: fb.chain([1e300], [1e4], [10.0]), ["m[0]"]),
    ("sweep-grid-huge", lambda: sweep_grid(0.0, 10.0, 1e-12, name="omega0"), ["omega0", "memory"]),
    ("modes-n-zero", lambda: fb.modes(fb.chain([1.0], [1.0]), 0), ["n"]),
]


@pytest.mark.parametrize("name,call,words", API_CASES, ids=[c[0] for c in API_CASES])
def test_public_api(name, call, words):
    with pytest.raises(FebeamError) as info:
        call()
    text = str(info.value)
    assert "\n" not in text
    for w in words:
        assert w.lower() in text.lower(), f"{w!r} not named in {text!r}"


def test_the_catalogue_holds_at_least_150_cases():
    assert len(MODEL_CASES) + len(FLAG_CASES) + len(API_CASES) >= 150


# ---------------------------------------------------------------- qeff of several records / UFF, and identify
@pytest.fixture(scope="module")
def test_records(tmp_path_factory):
    """Records of repeated tests, good and bad: febeam records (.npz) and UFF58 files."""
    pytest.importorskip("pyuff")
    from febeam.io import uff

    d = tmp_path_factory.mktemp("records")
    t = np.arange(2000) * 1e-3
    f = np.where(t < 0.2, np.sin(2 * np.pi * 50 * t), 0.0)
    x = 1e-3 * np.convolve(f, np.exp(-5 * t) * np.sin(2 * np.pi * 50 * t))[: t.size]

    def rec(name, tt=t, ff=f, xx=x, unit="m", **kw):
        n = tt.size
        channels = kw.pop("channels", {"load": ff[:n], "response": xx[:n]})
        units = {"load": "N", "response": unit} if "response" in channels else {}
        write_record(d / name, Record(t=tt, channels=channels, units=units, **{"omega_i": 0.0, **kw}))

    rec("a.npz")
    rec("b.npz", xx=1.01 * x)
    rec("velocity.npz", unit="m/s")
    rec("dt2.npz", tt=2 * t)
    rec("short.npz", tt=t[:1500])
    jitter = t.copy()
    jitter[700] += 1e-4 * 1e-3  # uniform to 1e-3 dt, but not the same grid as a.npz's (1e-6 dt)
    rec("jitter.npz", tt=jitter)
    uneven = t.copy()
    uneven[700] += 0.1 * 1e-3
    rec("uneven.npz", tt=uneven)
    rec("two.npz", channels={"load": f, "tip": x, "root": x})
    rec("wi1.npz", omega_i=1.0)
    rec("cf.npz", channels={"load": np.sin(2 * np.pi * 50 * t), "response": x}, signal="cf")
    uff.write_uff(d / "a.uff", [*uff.series_functions(t, f, {"r": x}), *uff.series_functions(t, f, {"r": 1.01 * x})])
    uff.write_uff(d / "velocity.uff", uff.series_functions(t, f, {"r": x}, response_quantity="velocity"))
    uff.write_uff(d / "dt2.uff", uff.series_functions(2 * t, f, {"r": x}))
    uff.write_uff(d / "force_only.uff", [uff.UffFunction("time", t, f, "force", name="load")])
    uff.write_uff(d / "frf.uff", [uff.UffFunction("frf", np.linspace(1, 100, 50), np.ones(50) + 0j, "displacement",
                                                  name="H")], round_abscissa=True)
    (d / "empty.uff").write_text("")
    (d / "random.uff").write_bytes(bytes(range(256)) * 4)
    (d / "truncated.uff").write_bytes((d / "a.uff").read_bytes()[:2000])
    (d / "text.uff").write_text("not a universal file\n")
    (d / "x.txt").write_text("t,load\n")
    (d / "empty.csv").write_text("")
    (d / "folder").mkdir()
    return d


# (id, argv with {d} for the records' folder, words: the file or argument, the value, what is allowed)
RECORD_CASES = [
    # qeff of several files: missing, empty, damaged, wrong kind
    ("qeffs-missing", ["qeff", "{d}/a.npz", "{d}/nope.npz"], ["nope.npz"]),
    ("qeffs-folder", ["qeff", "{d}/a.npz", "{d}/folder"], ["folder", ".npz or .csv"]),
    ("qeffs-suffix", ["qeff", "{d}/a.npz", "{d}/x.txt"], ["x.txt", "'.txt'", ".npz or .csv"]),
    ("qeffs-empty-csv", ["qeff", "{d}/a.npz", "{d}/empty.csv"], ["empty.csv"]),
    ("qeff-uff-missing", ["qeff", "{d}/nope.uff", "--omega-i", "0"], ["nope.uff"]),
    ("qeff-uff-empty", ["qeff", "{d}/empty.uff", "--omega-i", "0"], ["empty.uff", "dataset 58"]),
    ("qeff-uff-random", ["qeff", "{d}/random.uff", "--omega-i", "0"], ["random.uff", "dataset 58"]),
    ("qeff-uff-truncated", ["qeff", "{d}/truncated.uff", "--omega-i", "0"], ["truncated.uff"]),
    ("qeff-uff-text", ["qeff", "{d}/text.uff", "--omega-i", "0"], ["text.uff"]),
    ("qeff-uff-frf-only", ["qeff", "{d}/frf.uff", "--omega-i", "0"], ["frf.uff", "pairs of force and response"]),
    ("qeff-uff-force-only", ["qeff", "{d}/force_only.uff", "--omega-i", "0"], ["force_only.uff", "1 force",
                                                                                 "0 response"]),
    ("qeffs-continuous", ["qeff", "{d}/a.npz", "{d}/cf.npz"], ["cf.npz", "signal = cf"]),
    # incompatible records
    ("qeffs-dt", ["qeff", "{d}/a.npz", "{d}/dt2.npz"], ["dt2.npz", "0.002", "0.001", "one time grid"]),
    ("qeffs-length", ["qeff", "{d}/a.npz", "{d}/short.npz"], ["short.npz", "1500", "2000", "one time grid"]),
    ("qeffs-grid-jitter", ["qeff", "{d}/a.npz", "{d}/jitter.npz"], ["jitter.npz", "sample 700", "one time grid"]),
    ("qeffs-units", ["qeff", "{d}/a.npz", "{d}/velocity.npz"], ["velocity.npz", "'m/s'", "'m'", "one unit"]),
    ("qeff-uffs-units", ["qeff", "{d}/a.uff", "{d}/velocity.uff", "--omega-i", "0"], ["velocity.uff", "'m/s'",
                                                                                        "one unit"]),
    ("qeff-uffs-dt", ["qeff", "{d}/a.uff", "{d}/dt2.uff", "--omega-i", "0"], ["dt2.uff", "0.002", "one time grid"]),
    ("qeffs-omega-i-differ", ["qeff", "{d}/a.npz", "{d}/wi1.npz"], ["--omega-i", "0.0, 1.0"]),
    ("qeff-uff-no-omega-i", ["qeff", "{d}/a.uff"], ["--omega-i", "UFF"]),
    # column names
    ("qeffs-response-missing", ["qeff", "{d}/a.npz", "{d}/b.npz", "--response", "tip"], ["a.npz", "'tip'",
                                                                                        "load, response"]),
    ("qeffs-load-missing", ["qeff", "{d}/a.npz", "{d}/b.npz", "--load", "force"], ["a.npz", "'force'", "load, response"]),
    ("qeffs-response-ambiguous", ["qeff", "{d}/a.npz", "{d}/two.npz"], ["two.npz", "--response", "tip, root"]),
    ("qeff-uff-response", ["qeff", "{d}/a.uff", "--omega-i", "0", "--response", "r"], ["--response", "'r'", "a.uff",
                                                                                     ".csv/.npz"]),
    # numeric options, several records
    ("qeffs-points-few", ["qeff", "{d}/a.npz", "{d}/b.npz", "--points", "5"], ["--points", "5", ">= 11"]),
    ("qeffs-points-huge", ["qeff", "{d}/a.npz", "{d}/b.npz", "--points", "100000000"], ["--points", "100000000",
                                                                                        "memory"]),
    ("qeff-uff-points-few", ["qeff", "{d}/a.uff", "--omega-i", "0", "--points", "5"], ["--points", ">= 11"]),
    ("qeffs-omega-i-nan", ["qeff", "{d}/a.npz", "{d}/b.npz", "--omega-i", "nan"], ["--omega-i", "'nan'", "finite"]),
    ("qeffs-omega-i-inf", ["qeff", "{d}/a.npz", "{d}/b.npz", "--omega-i", "inf"], ["--omega-i", "'inf'", "finite"]),
    ("qeff-omega-i-nan", ["qeff", "{d}/a.npz", "--omega-i", "nan"], ["--omega-i", "'nan'", "finite"]),
    ("qeffs-omega-i-absent", ["qeff", "{d}/a.npz", "{d}/b.npz", "--omega-i", "1e5"], ["a.npz", "100000", "omega_i = 0"]),
    ("qeffs-mode-omega-negative", ["qeff", "{d}/a.npz", "{d}/b.npz", "--mode-omega", "-5"], ["--mode-omega", "'-5'",
                                                                                             "> 0"]),
    ("qeffs-mode-omega-nan", ["qeff", "{d}/a.npz", "{d}/b.npz", "--mode-omega", "nan"], ["--mode-omega", "finite"]),
    ("qeffs-band-pass-above-nyquist", ["qeff", "{d}/a.npz", "{d}/b.npz", "--band-pass", "1e6:2e6"],
     ["--band-pass", "1e+06:2e+06", "3141.59"]),
    ("qeffs-omega-above-nyquist", ["qeff", "{d}/a.npz", "{d}/b.npz", "--omega", "1e6:2e6"],
     ["--omega", "1e+06:2e+06", "0..pi/dt", "3141.59"]),
    ("qeff-omega-above-nyquist", ["qeff", "{d}/a.npz", "--omega", "1:2e6"], ["a.npz", "--omega", "3141.59"]),
    ("qeffs-window", ["qeff", "{d}/a.npz", "{d}/b.npz", "--window", "hann"], ["window", "'hann'"]),
    # identify: files
    ("identify-uff-empty", ["identify", "{d}/empty.uff"], ["empty.uff", "dataset 58"]),
    ("identify-uff-random", ["identify", "{d}/random.uff"], ["random.uff"]),
    ("identify-uff-truncated", ["identify", "{d}/truncated.uff"], ["truncated.uff"]),
    ("identify-uff-force-only", ["identify", "{d}/force_only.uff"], ["force_only.uff", "1 force", "0 response"]),
    ("identify-suffix", ["identify", "{d}/x.txt"], ["x.txt", ".npz or .csv"]),
    ("identify-folder", ["identify", "{d}/folder"], ["folder"]),
    ("identify-empty-csv", ["identify", "{d}/empty.csv"], ["empty.csv"]),
    ("identify-non-uniform", ["identify", "{d}/uneven.npz"], ["uneven.npz", "uniformly sampled", "sample 700"]),
    ("identify-second-missing", ["identify", "{d}/a.npz", "{d}/nope.npz"], ["nope.npz"]),
    # identify: columns (the same picker as qeff: target_* and load excluded)
    ("identify-response-ambiguous", ["identify", "{d}/two.npz"], ["two.npz", "--response", "tip, root"]),
    ("identify-response-missing", ["identify", "{d}/a.npz", "--response", "tip"], ["a.npz", "'tip'", "load, response"]),
    ("identify-uff-response", ["identify", "{d}/a.uff", "--response", "r"], ["--response", "a.uff", ".csv/.npz"]),
    # identify: numeric options
    ("identify-max-order-3", ["identify", "{d}/a.npz", "--max-order", "3"], ["--max-order", "'3'", ">= 4"]),
    ("identify-max-order-text", ["identify", "{d}/a.npz", "--max-order", "two"], ["--max-order", "'two'", ">= 4"]),
    ("identify-max-order-huge", ["identify", "{d}/a.npz", "--max-order", "1000000000"],
     ["a.npz", "--max-order 1000000000", "frequency lines", "1000"]),
    ("identify-modes-zero", ["identify", "{d}/a.npz", "--modes", "0"], ["--modes", "'0'", ">= 1"]),
    ("identify-function-zero", ["identify", "{d}/frf.uff", "--function", "0"], ["--function", "'0'", ">= 1"]),
    ("identify-function-beyond", ["identify", "{d}/frf.uff", "--function", "3"], ["--function 3", "frf.uff", "1..1"]),
    ("identify-band-empty", ["identify", "{d}/a.npz", "--band", "0:1"], ["a.npz", "--band", "0..1", "at least 8"]),
    ("identify-band-text", ["identify", "{d}/a.npz", "--band", "a:b"], ["--band", "'a:b'", "low:high"]),
    ("identify-band-nan", ["identify", "{d}/a.npz", "--band", "nan:5"], ["--band", "'nan:5'", "low < high"]),
    ("identify-estimator", ["identify", "{d}/a.npz", "--estimator", "H3"], ["--estimator", "'H3'", "H1"]),
    ("identify-plot-suffix", ["identify", "{d}/a.npz", "--plot", "{d}/stab.txt"], ["--plot", "stab.txt", ".png"]),
    ("identify-write-model-missing", ["identify", "{d}/a.npz", "--write-model", "{d}/nope.toml"], ["nope.toml"]),
    ("identify-write-model-not-toml", ["identify", "{d}/a.npz", "--write-model", "{d}/x.txt"], ["x.txt",
                                                                                              "not valid TOML"]),
]


@pytest.mark.parametrize("name,argv,words", RECORD_CASES, ids=[c[0] for c in RECORD_CASES])
def test_records_of_several_tests(test_records, capsys, name, argv, words):
    d = str(test_records)
    _check([a.replace("{d}", d) for a in argv], capsys, [w.replace("{d}", d) for w in words])


def test_several_good_records_are_accepted(test_records, capsys):
    """The averaged path takes what it should: two records, a record and a UFF file of the same unit and grid."""
    d = test_records
    assert main(["qeff", str(d / "a.npz"), str(d / "b.npz"), "--json"]) == 0
    assert main(["qeff", str(d / "a.npz"), str(d / "a.uff"), "--json"]) == 0
    capsys.readouterr()
