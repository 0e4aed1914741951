"""The paper's measurement chain in silico, through UFF58 files at every hand-over.

    hammer tests of the aluminium beam (Table 3's three damping ratios as the "true" beams), recorded by the
    model file's [measurement] instruments (vibrometer velocity, force sensor, anti-alias resampling to
    2560 Hz, 24-bit ADC, pre-trigger, 10 s record: febeam.measurement)
      -> UFF58 time records (force, vibrometer), one file per test
      -> identify omega_n, zeta per test (LSCF + local fit), mean and spread
      -> write them into a copy of models/aluminium.toml ([measured] only)
      -> omega_i* = zeta omega_n from the updated model
      -> the shaker test designed from the updated model (fb.design: drive, omega_i*, the usable record T_u,
         the Q_eff to expect as measured), recorded by the same instruments (repeated bursts, one noise
         realisation each) at omega_i = 0 and omega_i*
      -> UFF58 time records -> the chain's processing preset (force gated after the burst, T^-1, the record cut
         at the design's T_u) -> Q_eff from the files (H1 averaged over the bursts), checked against the
         design's 5-95 % band.  The shaker test runs on the updated model itself (omega_i exactly its omega_i*:
         near the top of that band, whose lower part is omega_i mis-set by the spread of zeta; a single burst
         can land just above it) and on the three beams the hammer tested, at the omega_i* planned from the
         model: their zeta mis-sets it as in the lab, and their Q_eff spread over the band

Run: ``python validation/workflow_impact.py [--quick] [--out DIR]``.  The shaker test's drive
(omega0 at omega_r*, N, F0), its omega_i* and its processed record (T_u) come from :func:`febeam.design` on
the updated model; the drive point, the vibrometer's place, the simulation step and length are the file's
``[experiment]``, the instruments its ``[measurement]``; all noise is drawn by
:func:`febeam.measurement.measure`.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

import numpy as np

import febeam as fb
from febeam.experiment.hammer import hammer_test
from febeam.frequency import qeff as Q
from febeam.frequency import spectral
from febeam.frequency.estimators import frf_estimate
from febeam.identify import impact
from febeam.io import uff
from febeam.measurement import Processed, SelectBand, best_processing, measure, transfer_function
from febeam.model.measured_table import write_measured

ROOT = Path(__file__).resolve().parents[1]
TABLE3_ZETA = (0.0034, 0.0038, 0.0035)  # the three impact tests of Table 3
TABLE3_OMEGA_N = 581.2  # rad/s
TIP_NODE = 41  # node numbers of a 40-element cantilever: 1 at the clamp, 41 at the tip
SHAKER_NODE = 5  # x = 0.0132 m: node 5 of 41
HAMMER_F0 = 20.0  # N: peak of the 1 ms hit, 45 % of the force sensor's range; the tip's peak velocity is ~5 m/s,
# half the vibrometer's range
BAND_POINTS = 4001  # frequencies of the DFT band round the target mode


def _records(paths):
    """(t, forces, responses) of every pair in the UFF files."""
    t, fs, xs = None, [], []
    for p in paths:
        tp, f, x = uff.time_pairs(uff.read_uff(p))
        t = tp if t is None else t
        fs.append(f)
        xs.append(x)
    return t, np.vstack(fs), np.vstack(xs)


def _response_sensor(chain):
    (sensor,) = (s for s in chain.sensors if s.quantity != "force")
    return sensor


def run(out: Path, quick: bool = False) -> dict:
    """Run the chain, writing its files under ``out``; return the numbers."""
    out.mkdir(parents=True, exist_ok=True)
    model_path = Path(shutil.copy(ROOT / "models" / "aluminium.toml", out / "aluminium.toml"))
    base = fb.load_model(model_path)
    truth, chain = base.system, base.measurement  # calibrated to 581.2 rad/s; the file's instruments
    dt_h, n_hits = (2e-4, 2) if quick else (1e-4, 5)
    # 1. hammer tests, recorded by the chain -> UFF58
    hammer_files = []
    for k, z in enumerate(TABLE3_ZETA):
        ht = hammer_test(fb.with_modal_damping(truth, [z]), "tip", dt=dt_h, n_hits=n_hits, amplitude=HAMMER_F0,
                         chain=chain, seed=k)
        funcs = []
        for j in range(n_hits):
            funcs += uff.series_functions(ht.t, ht.forces[j], {"tip": ht.responses[j]}, ref_node=TIP_NODE,
                                          nodes={"tip": TIP_NODE}, response_quantity=ht.quantity)
        hammer_files.append(uff.write_uff(out / f"hammer{k + 1}.uff", funcs))
    # 2. identify from the files
    ident = []
    for p in hammer_files:
        t, f, x = _records([p])
        est = frf_estimate(t, f, x)
        (mode,) = impact.identify(est.omega, est.H1, band=(300.0, 900.0)).modes
        ident.append(mode)
    s = impact.summarise([m.omega_n for m in ident], [m.zeta for m in ident])
    # 3. update the model ([measured] only) and read omega_i* back from it
    write_measured(model_path, 1, s.omega_n, s.zeta, note="validation/workflow_impact.py: simulated Table 3",
                   omega_n_se=[m.omega_n_se for m in ident], zeta_se=[m.zeta_se for m in ident])
    model = fb.load_model(model_path)
    wi_star = model.measured.omega_i_star
    # 4. design the shaker test from the updated model: drive, omega_i*, the usable record and the Q_eff to expect
    plan = fb.design(model, n_mc=20 if quick else 200, seed=0, progress=False).modes[0]
    ex = model.experiment
    # 5. the designed test, recorded by the chain: the file's simulation length and step (coarser with --quick),
    # on the updated model (omega_i exactly its omega_i*) and on the three beams the hammer tested (omega_i set from
    # the model, mis-set by their zeta as in the lab: the spread the design's band allows for)
    dt_s, n_bursts = (2e-4, 3) if quick else (ex.dt, 8)
    t = fb.time_grid(ex.duration, dt_s)
    rng = np.random.default_rng(10)
    shaker = dict(plan=plan, position=ex.position, chain=chain, t=t, n_bursts=n_bursts, rng=rng, out=out)
    qeff = {label: _shaker_test(model.system, wi, label, **shaker)
            for label, wi in (("0", 0.0), ("star", plan.omega_i_star))}
    beams = [_shaker_test(fb.with_modal_damping(truth, [z]), plan.omega_i_star, f"star_beam{k + 1}", **shaker)
             for k, z in enumerate(TABLE3_ZETA)]
    return {"identified": ident, "summary": s, "omega_i_star": wi_star, "qeff": qeff, "beams": beams,
            "model": model_path, "plan": plan, "files": hammer_files}


def _shaker_test(system, wi, label, *, plan, position, chain, t, n_bursts, rng, out) -> dict:
    """The designed burst test of ``system`` at decay exponent ``wi``: recorded -> UFF58 -> processed -> Q_eff."""
    sensor = _response_sensor(chain)
    burst = fb.T(fb.ToneBurst(plan.amplitude, plan.omega0, plan.cycles), wi)
    res = fb.simulate(system, fb.PointForce(burst, at=position), t, outputs=[sensor.output()], progress="")
    history = {sensor.quantity: res.outputs[res.names[0]], "force": res.load}
    funcs = []
    for _ in range(n_bursts):
        rec = measure(t, history, chain, rng)
        funcs += uff.series_functions(rec.t, rec["force"], {"tip": rec[sensor.name]}, ref_node=SHAKER_NODE,
                                      nodes={"tip": TIP_NODE}, response_quantity=sensor.quantity)
    path = uff.write_uff(out / f"shaker_omega_i_{label}.uff", funcs)
    # 6. Q_eff from the file: each burst through the chain's "best" processing with the design's gate (end of the
    # burst) and usable record, H1 averaged over the bursts; one burst alone; the simulated (noise-free)
    # histories processed alike
    steps = best_processing(gate=plan.burst_duration, stop=plan.stop)
    tt, f, xs = _records([path])
    bursts = [steps(Processed(tt, x, fr, sensor.quantity, wi)) for fr, x in zip(f, xs)]
    band = spectral.load_band(bursts[0].t, bursts[0].force, 0.0)  # of the target load (T^-1 applied)
    select = SelectBand(band.omega_low, band.omega_high, BAND_POINTS)
    omega = np.linspace(select.low, select.high, select.points)
    avg = frf_estimate(bursts[0].t, [b.force for b in bursts], [b.response for b in bursts], 0.0, omega)
    ideal = steps(Processed(t, history[sensor.quantity], history["force"], sensor.quantity, wi))
    return {"omega_i": wi, "averaged": Q.qeff(avg).q_eff, "one_burst": Q.qeff(transfer_function(select(bursts[0]))).q_eff,
            "noise_free": Q.qeff(transfer_function(select(ideal))).q_eff, "record": float(bursts[0].t[-1])}


def report(v: dict) -> str:
    """The numbers as a markdown table."""
    s = v["summary"]
    lines = ["| quantity | febeam (from the UFF files) | input / paper |", "|---|---|---|"]
    for k, (m, z) in enumerate(zip(v["identified"], TABLE3_ZETA)):
        lines.append(f"| test {k + 1}: omega_n [rad/s], zeta | {m.omega_n:.5g} +- {m.omega_n_se:.2g}, "
                     f"{m.zeta:.5g} +- {m.zeta_se:.2g} | {TABLE3_OMEGA_N}, {z} |")
    lines.append(f"| zeta mean (sd) | {s.zeta_mean:.5g} ({s.zeta_sd:.4g}) | 0.003567 (2.0817e-4) |")
    lines.append(f"| omega_i* = zeta omega_n [rad/s] | {v['omega_i_star']:.4g} | 2.07 (Table 4 used 1.9) |")
    d = v["plan"]
    lines.append(f"| design: drive | burst of {d.cycles} cycles at {d.omega0:.5g} rad/s, F0 = {d.amplitude:.3g} N; "
                 f"usable record T_u = {d.usable_record:.3g} s, processed to {d.stop:.3g} s | |")
    q_med = d.chosen.q_median
    lines.append(f"| design: Q_eff at omega_i* as measured, median [5-95 %] | "
                 f"{q_med:.5g} [{d.chosen.q_low:.5g}, {d.chosen.q_high:.5g}] | |" if q_med is not None else
                 "| design: Q_eff at omega_i* as measured | no estimate | |")
    for label, q in v["qeff"].items():
        lines.append(f"| Q_eff at omega_i = {q['omega_i']:.4g} rad/s over {q['record']:.4g} s: burst-averaged H1 / "
                     f"one burst / noise-free | {q['averaged']:.5g} / {q['one_burst']:.5g} / {q['noise_free']:.5g} | |")
    for k, (q, z) in enumerate(zip(v["beams"], TABLE3_ZETA)):
        lines.append(f"| beam {k + 1} (zeta {z}) at the planned omega_i* = {q['omega_i']:.4g} rad/s: burst-averaged "
                     f"H1 / one burst / noise-free | {q['averaged']:.5g} / {q['one_burst']:.5g} / "
                     f"{q['noise_free']:.5g} | |")
    if q_med is not None:
        measured = [("model", v["qeff"]["star"]["averaged"])] + [
            (f"beam {k + 1}", q["averaged"]) for k, q in enumerate(v["beams"])]
        inside = all(d.chosen.q_low <= q <= d.chosen.q_high for _, q in measured)
        lines.append(f"| measured Q_eff at the planned omega_i* inside the design's 5-95 % band "
                     f"[{d.chosen.q_low:.5g}, {d.chosen.q_high:.5g}] | {'yes' if inside else 'NO'}: "
                     + ", ".join(f"{n} {q:.5g}" for n, q in measured) + " | |")
    return "\n".join(lines)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true", help="coarser sampling, fewer hits and bursts (CI)")
    p.add_argument("--out", default=str(ROOT / "validation" / "out" / "workflow_impact"), help="output folder")
    a = p.parse_args(argv)
    v = run(Path(a.out), quick=a.quick)
    text = report(v)
    (Path(a.out) / "workflow_impact.md").write_text(text + "\n", encoding="utf-8")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
