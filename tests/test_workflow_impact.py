"""validation/workflow_impact.py: hammer -> UFF58 -> identify -> model -> shaker -> UFF58 -> Q_eff."""

import sys
from pathlib import Path

import pytest

pytest.importorskip("pyuff")
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from validation import workflow_impact as W  # noqa: E402


@pytest.mark.slow
def test_chain_recovers_table3_and_qeff(tmp_path):
    v = W.run(tmp_path, quick=True)
    for m, z in zip(v["identified"], W.TABLE3_ZETA):
        assert abs(m.omega_n / W.TABLE3_OMEGA_N - 1) < 1e-3 and abs(m.zeta / z - 1) < 0.05
    assert v["summary"].zeta_sd == pytest.approx(2.0817e-4, rel=0.1)
    assert v["omega_i_star"] == pytest.approx(2.07, rel=0.01)  # Table 3's zeta omega_n
    q0 = v["qeff"]["0"]
    assert q0["averaged"] == pytest.approx(1 / (2 * v["summary"].zeta_mean), rel=0.03)  # Q = 1/(2 zeta)
    assert v["qeff"]["star"]["noise_free"] > 2 * q0["noise_free"]  # the paper's point: omega_i* sharpens the peak
    assert "[measured]             # validation/workflow_impact.py" in v["model"].read_text()
    # the shaker test is the one febeam.design planned: drive at omega_r*, the record processed up to the usable
    # record T_u; at omega_i* its noise-free Q_eff is the burst's finite-record law over that record (independent
    # closed form, omega_d T' / 5.566 with T' = T_u - t_b / 2)
    from febeam.frequency.theory import record_limit

    plan = v["plan"]
    assert plan.omega0 == pytest.approx(plan.omega_r_star, rel=1e-9)
    star = v["qeff"]["star"]
    assert plan.stop > 5.0 and star["record"] == pytest.approx(plan.stop, abs=1 / 2560)  # T_u, not a shorter cap
    T = plan.stop - plan.burst_duration / 2
    assert star["noise_free"] == pytest.approx(float(record_limit(plan.omega_r_star, T)), rel=0.03)
    # as measured (the chain's noise and ADC, H1 over the bursts) it lies in the band the design predicted, on the
    # model and on the three beams the hammer tested, whose zeta mis-sets the planned omega_i* as in the lab
    for q in [star, *v["beams"]]:
        assert plan.chosen.q_low <= q["averaged"] <= plan.chosen.q_high
    # the mis-set costs Q_eff: each beam's noise-free value lies below the exactly set model's
    assert all(q["noise_free"] < star["noise_free"] for q in v["beams"])
