"""The exact integrator's fast paths: decimated output, time chunks, the reduced complex-mode path.

References: the undecimated run (decimation must not change a returned sample), the matrix
exponential of the augmented state-space system (:func:`febeam.transient.reference.expm_reference`,
shares no code with the modal integrator) and the dense complex-mode path (itself checked against
the matrix exponential in test_transient_exact.py).
"""

import numpy as np
import pytest
import scipy.sparse as sp

import febeam
import febeam.numerics.block_response as block_response
import febeam.transient.modal as modal
from febeam.errors import AnalysisError
from febeam.excitation.signals import ExpSignal, Piece, Sampled, ToneBurst
from febeam.transient import BaseExcitation, ExactModal, Output, PointForce, simulate, time_grid
from test_transient_exact import reference  # the problem simulate builds, through expm_reference

ROUND_OFF = 1e-12  # same arithmetic, other order of operations
OUTPUTS = ["tip", Output("tip", "velocity"), Output(0.05, "acceleration")]
BURST = PointForce(ToneBurst(1.0, 565.0, 48, 1.9), at="tip")


def rel_err(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


def beam(n_elements=10, dashpot=0.0, alpha=None):
    """The paper's aluminium cantilever; optionally a general C: alpha M plus a dashpot [N s/m] at mid-span."""
    b = febeam.Beam.rectangular(0.132, 20.32e-3, 2.03e-3, 68e9, 2700.0, n_elements=n_elements)
    s0 = febeam.rayleigh_for_modes(b.system(), [1, 2], [0.0036, 0.0036])[0]
    if not dashpot:
        return s0
    C = (alpha * sp.csr_array(s0.M) if alpha is not None else sp.csr_array(s0.damping_matrix())).tolil()
    i = s0.dof_labels.index(f"w{n_elements // 2}")
    C[i, i] += dashpot
    return febeam.LinearSystem(M=s0.M, K=s0.K, C=C.tocsr(), dof_labels=s0.dof_labels, mesh=s0.mesh,
                               name="dashpot beam")


@pytest.mark.parametrize("every", [1, 7, 64])
def test_decimated_samples_are_those_of_the_full_run(every):
    sys_ = beam()
    t = time_grid(0.2, 1e-5)  # the burst ends near 0.27 s: forced span, then free decay; 20000 steps
    x0 = 1e-6 * febeam.modes(sys_, 1).shapes[:, 0]
    full = simulate(sys_, BURST, t, outputs=OUTPUTS, x0=x0, field=True)
    dec = simulate(sys_, BURST, t, outputs=OUTPUTS, x0=x0, field=True, decimate=every)
    np.testing.assert_array_equal(dec.t, t[::every])
    np.testing.assert_array_equal(dec.loads, full.loads[::every])
    for name in full.names:
        assert rel_err(dec[name], full[name][::every]) < ROUND_OFF, name
    for a, b in ((dec.displacement, full.displacement), (dec.velocity, full.velocity),
                 (dec.acceleration, full.acceleration)):
        assert a.shape == b[::every].shape and rel_err(a, b[::every]) < ROUND_OFF
    assert dec.counters["decimate"] == every


def test_decimation_after_the_load_and_in_the_z_frame():
    sys_ = beam()
    t = time_grid(0.6, 2e-5)  # 0.33 s of free decay after the burst, evaluated in closed form
    for kw in ({}, {"shift": 1.9}):
        full = simulate(sys_, BURST, t, outputs=OUTPUTS, **kw)
        dec = simulate(sys_, BURST, t, outputs=OUTPUTS, method=ExactModal(decimate=13), **kw)
        for name in full.names:
            assert rel_err(dec[name], full[name][::13]) < ROUND_OFF, (kw, name)


def test_decimated_base_excitation_in_the_absolute_frame():
    sys_ = febeam.chain([2.0, 0.5], [600.0, 3000.0]).with_rayleigh(0.3, 2e-4)
    t = time_grid(2.0, 1e-3)
    load = BaseExcitation(ToneBurst(3.0, 20.0, 6, 0.5))
    outs = [Output("x2", "acceleration", frame="absolute"), Output("x1", frame="absolute")]
    for shift in (0.0, 0.5):
        full = simulate(sys_, load, t, outputs=outs, shift=shift)
        dec = simulate(sys_, load, t, outputs=outs, shift=shift, decimate=9)
        for name in full.names:
            assert rel_err(dec[name], full[name][::9]) < ROUND_OFF, (shift, name)
        np.testing.assert_allclose(dec.loads, full.loads[::9], rtol=1e-15, atol=0)


def test_direct_integrators_return_the_decimated_samples():
    sys_ = febeam.chain([2.0, 0.5], [600.0, 3000.0], [4.0, 0.4])
    t = time_grid(1.0, 1e-3)
    load = PointForce(ToneBurst(1.0, 15.4, 6, 0.7869), at="x2")
    full = simulate(sys_, load, t, method="newmark", outputs=["x2"])
    dec = simulate(sys_, load, t, method="newmark", outputs=["x2"], decimate=4)
    np.testing.assert_array_equal(dec["x2_displacement"], full["x2_displacement"][::4])
    np.testing.assert_array_equal(dec.t, t[::4])


@pytest.mark.parametrize("bad", [0, -2, 1.5, True])
def test_bad_decimation_is_refused(bad):
    sys_ = beam(4)
    with pytest.raises(AnalysisError, match="decimate"):
        simulate(sys_, BURST, time_grid(0.01, 1e-4), decimate=bad)
    with pytest.raises(AnalysisError, match="decimate"):
        ExactModal(decimate=bad)


def test_a_window_opening_late_inside_a_step_against_expm():
    """Free motion from the initial state before the load, the forced span, free decay after it."""
    sys_ = febeam.chain([2.0, 0.5], [600.0, 3000.0]).with_rayleigh(0.3, 2e-4)
    s = np.array([-0.5 + 40j, -1.0 + 90j])
    sig = ExpSignal((Piece(0.3337, 1.2113, np.array([1.0, -0.4j]), s),), name="late window")
    t = time_grid(3.0, 7e-3)  # both window edges fall inside steps
    kw = dict(outputs=["x1", Output("x2", "velocity"), Output("x2", "acceleration")], x0=[1e-3, -2e-3])
    r = simulate(sys_, PointForce(sig, at="x2"), t, **kw)
    Y = reference(sys_, PointForce(sig, at="x2"), t, **kw)
    assert 0 < r.counters["forced_steps"] < len(t) - 1
    for k, name in enumerate(r.names):
        assert rel_err(r[name], Y[:, k]) < 1e-9, name


def test_time_chunks_give_the_unchunked_result(monkeypatch):
    sys_ = beam(8)
    t = time_grid(0.06, 1e-5)
    g = np.sin(900.0 * t) * np.exp(-20.0 * t)  # a sampled load over the whole record: 6000 forced steps
    load = [PointForce(Sampled(t, g), at="tip"), BURST]
    whole = {k: simulate(sys_, load, t, outputs=OUTPUTS, decimate=3, method=ExactModal(kernel=k))
             for k in ("block", "recurrence")}
    monkeypatch.setattr(modal, "CHUNK_BYTES", 1)  # the smallest chunk: 1024 steps
    monkeypatch.setattr(modal, "FREE_ROWS", 97)
    monkeypatch.setattr(modal, "FREE_CHUNK", 300)
    monkeypatch.setattr(modal, "LOAD_ROWS", 1000)
    monkeypatch.setattr(modal, "SCAN_CHUNK", 777)
    monkeypatch.setattr(block_response, "CHUNK_STEPS", 200)
    for kernel, w in whole.items():
        chunked = simulate(sys_, load, t, outputs=OUTPUTS, decimate=3, method=ExactModal(kernel=kernel))
        for name in w.names:
            assert rel_err(chunked[name], w[name]) < ROUND_OFF, (kernel, name)


def test_reduced_complex_modes_against_expm():
    """Lowest complex modes of a beam with a dashpot (general C) plus the static correction of the rest."""
    sys_ = beam(6, dashpot=0.02, alpha=2.0)  # 12 DOFs, every mode oscillating
    t = time_grid(0.05, 1e-5)
    x0 = 1e-6 * febeam.modes(sys_, 2).shapes[:, 1]
    Y = reference(sys_, BURST, t, outputs=OUTPUTS, x0=x0)
    errs = {}
    for n_modes in (4, 8, 11):
        r = simulate(sys_, BURST, t, outputs=OUTPUTS, x0=x0, method=ExactModal(n_modes=n_modes))
        assert r.counters["modal_path"] == "state-space (reduced)" and r.counters["coordinates"] == n_modes
        errs[n_modes] = [rel_err(r[name], Y[:, k]) for k, name in enumerate(r.names)]
    # The static correction is of the displacement: there it leaves (omega_load / omega_cut)^2 of
    # the left-out modes' share; velocity and acceleration keep their first-order share (R f').
    assert errs[8][0] < 1e-9 and errs[11][0] < 1e-9
    for k in (1, 2):
        assert errs[11][k] < errs[8][k] < errs[4][k] and errs[11][k] < 1e-5


def test_reduced_path_converges_to_the_dense_one_with_the_cutoff():
    sys_ = beam(20, dashpot=0.02)  # Rayleigh (high modes overdamped) plus a dashpot: general C
    t = time_grid(0.1, 1e-5)
    dense = simulate(sys_, BURST, t, outputs=OUTPUTS)
    assert dense.counters["modal_path"] == "state-space"
    errs = []
    for omega_max in (2e4, 1.2e5):
        r = simulate(sys_, BURST, t, outputs=OUTPUTS, method=ExactModal(omega_max=omega_max))
        errs.append(rel_err(r["tip_displacement"], dense["tip_displacement"]))
    # The static correction leaves ~ (omega_load / omega_cut)^2 of the truncated modes' static share.
    assert errs[1] < 1e-7 and errs[1] < errs[0] / 5


def test_large_general_c_takes_the_reduced_path(monkeypatch):
    sys_ = beam(20, dashpot=0.02)
    t = time_grid(0.05, 1e-5)
    dense = simulate(sys_, BURST, t)
    monkeypatch.setattr(modal, "STATE_SPACE_LIMIT", 30)  # the dense path stops below this system's 40 DOFs
    r = simulate(sys_, BURST, t)
    assert r.counters["modal_path"] == "state-space (reduced)"
    assert rel_err(r["tip_displacement"], dense["tip_displacement"]) < 1e-7


def test_reduced_path_refuses_an_unsymmetric_c_and_a_band():
    s0 = beam(4)
    C = s0.dense("C")
    C[0, 1] += 1e-3
    sys_ = febeam.LinearSystem(M=s0.M, K=s0.K, C=C, dof_labels=s0.dof_labels, mesh=s0.mesh)
    t = time_grid(0.01, 1e-4)
    with pytest.raises(AnalysisError, match="symmetric"):
        simulate(sys_, BURST, t, method=ExactModal(n_modes=3))
    with pytest.raises(AnalysisError, match="band"):
        simulate(sys_, BURST, t, method=ExactModal(band=(1.0, 1e4)))


@pytest.mark.parametrize("bad", [101, 10**20])
def test_a_decimation_beyond_the_record_is_refused(bad):
    """100 steps: decimate=100 returns the first and last samples; more would return one sample (no record)."""
    sys_ = beam(4)
    t = time_grid(0.01, 1e-4)
    assert len(simulate(sys_, BURST, t, decimate=100).t) == 2
    with pytest.raises(AnalysisError, match=f"decimate must be at most the record's 100 steps.*got {bad}"):
        simulate(sys_, BURST, t, decimate=bad)
    with pytest.raises(AnalysisError, match="at most the record's 100 steps"):
        simulate(sys_, BURST, t, method=ExactModal(decimate=bad))
