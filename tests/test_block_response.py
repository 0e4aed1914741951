"""The block kernel of the exact integrator, the lazily described time grid and memory on long records.

References: a plain-Python recurrence written here (eta[n+1] = mu eta[n] + u[n], one step at a time);
the matrix exponential of the augmented state-space system (expm_reference, no modal code); DOP853
(scipy.integrate.solve_ivp at rtol 1e-12) on a single oscillator driven at its own pole; the
per-coordinate recurrence of the same integrator (kernel="recurrence", lfilter) for old-vs-new
agreement; np.searchsorted and Signal.__call__ for the grid helpers.
"""

import tracemalloc

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import febeam
import febeam.numerics.block_response as br
from febeam.errors import AnalysisError
from febeam.excitation.signals import ComplexFrequency, ExpSignal, Piece, Sampled, ToneBurst
from febeam.numerics.exponential import exp_on_grid
from febeam.numerics.timegrid import UniformGrid, as_grid
from febeam.transient import ExactModal, Output, PointForce, simulate, time_grid
from test_transient_exact import reference  # the problem simulate builds, through expm_reference

ROUND_OFF = 1e-12


def rel_err(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


def _plain(lam, h, W, eta, weights, x, impulses, a, last):
    """Outputs Re(W^T eta[n]) at samples a..last and eta at every sample, one step at a time."""
    m = len(lam)
    mu = [complex(np.exp(l * h)) for l in lam]
    e = [complex(v) for v in eta]
    Y = {a: [sum((W[j, c] * e[j]).real for j in range(m)) for c in range(W.shape[1])]}
    states = {a: list(e)}
    for n in range(a, last):
        u = [sum(weights[j, p] * x[p][n] for p in range(weights.shape[1])) for j in range(m)]
        for k, d in impulses:
            if k == n:
                u = [u[j] + d[j] for j in range(m)]
        e = [mu[j] * e[j] + u[j] for j in range(m)]
        Y[n + 1] = [sum((W[j, c] * e[j]).real for j in range(m)) for c in range(W.shape[1])]
        states[n + 1] = list(e)
    return Y, states


@pytest.mark.parametrize("every", [1, 3, 64, 100])
@pytest.mark.parametrize("chunk", [br.CHUNK_STEPS, 128])
def test_kernel_against_a_plain_recurrence(every, chunk, monkeypatch):
    monkeypatch.setattr(br, "CHUNK_STEPS", chunk)  # 128: many chunks, the state carried across them
    rng = np.random.default_rng(7)
    m, n_p, n_cols, h = 5, 3, 2, 1e-3
    lam = -rng.uniform(0.5, 30, m) + 1j * rng.uniform(-400, 400, m)
    lam[0] = -4.0  # a real (overdamped) coordinate
    W = rng.standard_normal((m, n_cols)) + 1j * rng.standard_normal((m, n_cols))
    weights = rng.standard_normal((m, n_p)) + 1j * rng.standard_normal((m, n_p))
    eta = rng.standard_normal(m) + 1j * rng.standard_normal(m)
    a, b, last = 17, 700, 905
    x = rng.standard_normal((n_p, last + 1))
    x[:, b:] = 0.0  # no input from step b on
    impulses = ((23, rng.standard_normal(m) + 0j), (699, 1j * rng.standard_normal(m)))
    inputs = br.BlockInputs(weights, lambda lo, hi: x[:, lo:hi], impulses)
    n_rows = last // every + 1
    out = np.zeros((n_rows, n_cols))
    end, state = br.forced_outputs(out, W, lam, h, eta, a, b, last, every, inputs)
    Y, states = _plain(lam, h, W, eta, weights, x, impulses, a, last)
    assert b <= end <= last and (end - a) % br.block_length(every) == 0
    scale = max(abs(v) for row in Y.values() for v in row)
    for r in range(n_rows):
        n = r * every
        want = Y[n] if a < n <= end else [0.0] * n_cols
        assert np.abs(out[r] - want).max() < 1e-12 * scale, (r, n)
    assert np.abs(state - np.array(states[end])).max() < 1e-12 * np.abs(eta).max()


def test_kernel_blocks_past_the_record_end_add_nothing_beyond_it():
    lam, W = np.array([-3.0 + 50j]), np.array([[1.0 + 0j]])
    inputs = br.BlockInputs(np.ones((1, 1), complex), lambda lo, hi: np.ones((1, hi - lo)))
    out = np.zeros((11, 1))
    end, state = br.forced_outputs(out, W, lam, 1e-2, np.array([0j]), 0, 10, 10, 1, inputs)
    assert end == 10 and state is None  # one block of 64 steps reaches past the last sample
    Y, _ = _plain(lam, 1e-2, W, [0j], np.ones((1, 1)), np.ones((1, 11)), (), 0, 10)
    np.testing.assert_allclose(out[:, 0], [Y[n][0] for n in range(11)], rtol=1e-13, atol=1e-15)


def _beam(n_elements=8):
    b = febeam.Beam.rectangular(0.132, 20.32e-3, 2.03e-3, 68e9, 2700.0, n_elements=n_elements)
    return febeam.rayleigh_for_modes(b.system(), [1, 2], [0.0036, 0.0036])[0]


BURST = PointForce(ToneBurst(1.0, 565.0, 48, 1.9), at="tip")
OUTPUTS = ["tip", Output(0.066, "velocity"), Output("tip", "acceleration")]


@pytest.mark.parametrize("every", [1, 7])
def test_block_and_recurrence_kernels_agree_to_round_off(every):
    """Old (one lfilter per coordinate) and new (block products) paths, a burst and a sampled load, x0."""
    sys_ = _beam()
    t = time_grid(0.4, 1e-5)
    g = np.sin(900.0 * t[:20001]) * np.exp(-20.0 * t[:20001])
    loads = [BURST, PointForce(Sampled(t[:20001], g), at=0.05)]
    x0 = 1e-6 * febeam.modes(sys_, 1).shapes[:, 0]
    runs = {k: simulate(sys_, loads, t, outputs=OUTPUTS, x0=x0, decimate=every, method=ExactModal(kernel=k))
            for k in ("block", "recurrence")}
    assert runs["block"].counters["kernel"] == "block" and runs["recurrence"].counters["kernel"] == "recurrence"
    for name in runs["block"].names:  # measured: 6e-13 (block vs recurrence, 2 s aluminium benchmark)
        assert rel_err(runs["block"][name], runs["recurrence"][name]) < ROUND_OFF, name


def test_block_kernel_on_a_general_damping_matrix_against_expm():
    sys_ = febeam.chain([2.0, 0.5], [600.0, 3000.0], [4.0, 0.4])  # non-proportional C: complex modes
    s = np.array([-0.5 + 40j, -1.0 + 90j])
    sig = ExpSignal((Piece(0.3337, 1.2113, np.array([1.0, -0.4j]), s),), name="late window")  # edges inside steps
    t = time_grid(3.0, 7e-3)
    kw = dict(outputs=["x1", Output("x2", "velocity"), Output("x2", "acceleration")], x0=[1e-3, -2e-3])
    r = simulate(sys_, PointForce(sig, at="x2"), t, method=ExactModal(kernel="block"), decimate=3, **kw)
    Y = reference(sys_, PointForce(sig, at="x2"), t, **kw)[::3]
    assert r.counters["kernel"] == "block"
    for k, name in enumerate(r.names):
        assert rel_err(r[name], Y[:, k]) < 1e-9, name


def test_block_kernel_at_resonance_against_dop853():
    """A single oscillator driven at its own pole, s = lambda: the response grows like t e^{lambda t}."""
    m, k, c = 1.0, 1e4, 10.0
    wn, z = 100.0, c / (2 * 100.0)
    wi, wd = z * wn, wn * np.sqrt(1 - z * z)
    sys_ = febeam.sdof(m, k, c)
    sig = ComplexFrequency(1.0, wd, wi)  # F0 e^{-wi t} sin(wd t): the load's exponent is the pole
    t = time_grid(1.0, 1e-4)
    r = simulate(sys_, PointForce(sig, at="x1"), t, outputs=["x1"], method=ExactModal(kernel="block"))

    def rhs(tt, y):
        return [y[1], (np.exp(-wi * tt) * np.sin(wd * tt) - c * y[1] - k * y[0]) / m]

    sol = solve_ivp(rhs, (0.0, 1.0), [0.0, 0.0], method="DOP853", rtol=1e-12, atol=1e-16, t_eval=np.asarray(t))
    assert rel_err(r["x1_displacement"], sol.y[0]) < 1e-9


def test_lazy_and_array_grids_give_the_same_run():
    sys_ = _beam(6)
    t = time_grid(0.35, 1e-5)
    g = np.sin(700.0 * t[:9001]) * np.exp(-30.0 * t[:9001])
    loads = [BURST, PointForce(Sampled(t[:9001], g), at=0.04)]
    lazy = simulate(sys_, loads, time_grid(0.35, 1e-5, lazy=True), outputs=OUTPUTS, decimate=5)
    arr = simulate(sys_, loads, t, outputs=OUTPUTS, decimate=5)
    np.testing.assert_array_equal(lazy.t, arr.t)
    np.testing.assert_array_equal(lazy.loads, arr.loads)
    for name in arr.names:
        np.testing.assert_array_equal(lazy[name], arr[name])
    nm = simulate(sys_, BURST, time_grid(0.002, 1e-5, lazy=True), method="newmark")  # step-by-step: materialised
    assert len(nm.t) == 201


def test_memory_of_a_long_record_is_that_of_its_returned_samples():
    """One output, decimated: the peak grows with the returned samples, not with the steps (no per-mode arrays)."""
    sys_ = febeam.chain([2.0, 0.5], [600.0, 3000.0]).with_rayleigh(0.3, 2e-4)
    load = PointForce(ToneBurst(1.0, 20.0, 6, 0.5), at="x2")  # 0.94 s of load, then free decay
    every, dt = 1000, 1e-4
    simulate(sys_, load, time_grid(1.0, dt, lazy=True), outputs=["x1"], decimate=every)  # warm up
    peaks = {}
    for duration in (200.0, 2000.0):  # 2e6 and 2e7 steps
        tracemalloc.start()
        r = simulate(sys_, load, time_grid(duration, dt, lazy=True), outputs=["x1"], decimate=every)
        peaks[duration] = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        assert len(r.t) == int(round(duration / dt)) // every + 1
    steps = 2e7
    rows = steps / every
    # a full-length array of one complex coordinate would be 16 B a step (320 MB); the working set is fixed
    assert peaks[2000.0] < 16e6, peaks
    assert peaks[2000.0] - peaks[200.0] < 64 * 0.9 * rows + 2e6, peaks


def test_uniform_grid_counts_as_searchsorted():
    g = UniformGrid(0.3, 1e-3, 5001)
    t = g.times()
    rng = np.random.default_rng(1)
    xs = np.concatenate([rng.uniform(0.2, 5.4, 200), t[::97], [np.inf, -np.inf]])
    for x in xs:
        for side in ("left", "right"):
            assert g.count_before(x, side) == np.searchsorted(t, x, side)
            assert g.count_before(x, side, 13, 4000, 7) == np.searchsorted(t[13:4000:7], x, side)
    assert g[0] == t[0] and g[-1] == t[-1] and len(g) == 5001 and g.end == t[-1]
    np.testing.assert_array_equal(np.asarray(g), t)
    with pytest.raises(AnalysisError, match="outside the grid"):
        g[5001]


def test_grid_check_in_chunks_finds_a_late_bad_sample():
    t = np.arange(700_001) * 1e-5  # the check inspects 2^18 samples at a time
    assert as_grid(t) == UniformGrid(0.0, t[-1] / 700_000, 700_001)
    bad = t.copy()
    bad[650_000] += 1e-3 * 1e-5
    with pytest.raises(AnalysisError, match="sample 650000"):
        as_grid(bad)
    bad = t.copy()
    bad[600_001] = np.nan
    with pytest.raises(AnalysisError, match="finite"):
        as_grid(bad)


@pytest.mark.parametrize("sig", [ToneBurst(2.0, 565.0, 48, 1.9), ComplexFrequency(1.0, 99.87, 5.0),
                                 Sampled([0.0, 0.1, 0.25], [0.0, 1.0, -0.5])])
def test_signal_on_a_grid_is_the_signal_at_its_times(sig):
    g = UniformGrid(0.0, 1e-5, 60_001)
    # both round the phase s t (a time times a rate) differently: eps |s| t apart at most, a few times over
    phase = max((np.abs(p.s).max() * min(p.stop, g.end) for p in (sig.pieces or ())), default=0.0)
    for lo, hi, step in ((0, None, 1), (3, 50_000, 7), (1000, 60_001, 1000)):
        want = sig(g.times(lo, hi, step))
        got = sig.on_grid(g, lo, hi, step)
        assert np.abs(got - want).max() <= 8 * 2.2e-16 * phase * max(np.abs(want).max(), 1e-300), (lo, hi, step)
    full = sig.on_grid(g)
    np.testing.assert_array_equal(sig.on_grid(g, 3, 50_000, 7), full[3:50_000:7])  # same value whatever the range


def test_exp_on_grid_against_direct_exponentials():
    s = np.array([-1.9 + 553.2j, 3.0 - 20j])
    n = np.arange(5, 100_000, 3)
    want = np.exp(np.multiply.outer(s, 0.25 + 1e-5 * n))
    got = exp_on_grid(s, 0.25, 1e-5, 5, 100_000, 3)
    phase = np.abs(s)[:, None] * (0.25 + 1e-5 * n)  # |s t|: the round-off of the phase, eps |s t|, is in both
    assert (np.abs(got / want - 1) <= 8 * 2.2e-16 * (1 + phase)).all()
    np.testing.assert_array_equal(exp_on_grid(s, 0.25, 1e-5, 5, 100_000, 1)[:, ::3], got)  # whatever the stride


def test_a_coarse_decimation_takes_the_recurrence_with_the_same_samples():
    sys_ = febeam.chain([2.0, 0.5], [600.0, 3000.0]).with_rayleigh(0.3, 2e-4)
    load = PointForce(ToneBurst(1.0, 20.0, 6, 0.5), at="x2")
    t = time_grid(5.0, 1e-4, lazy=True)
    full = simulate(sys_, load, t, outputs=["x1"])
    dec = simulate(sys_, load, t, outputs=["x1"], decimate=5000, method=ExactModal(kernel="block"))
    assert full.counters["kernel"] == "block" and dec.counters["kernel"] == "recurrence"
    assert rel_err(dec["x1_displacement"], full["x1_displacement"][::5000]) < ROUND_OFF


@pytest.mark.parametrize("kernel", ["block", "recurrence"])
def test_free_vibration_when_the_load_is_zero_on_the_grid(kernel):
    """x0 and a load that vanishes on the record: the motion is the free decay (expm reference, and newmark)."""
    sys_ = febeam.chain([2.0, 0.5], [600.0, 3000.0], [4.0, 0.4])
    late = PointForce(ExpSignal((Piece(5.0, 6.0, np.array([1.0]), np.array([3.0 + 5j])),)), at="x2")
    t = time_grid(1.0, 1e-3)
    kw = dict(outputs=["x1"], x0=[1e-3, 0.0])
    r = simulate(sys_, late, t, method=ExactModal(kernel=kernel), **kw)
    Y = reference(sys_, late, t, **kw)
    assert rel_err(r["x1_displacement"], Y[:, 0]) < 1e-9


@pytest.mark.parametrize("t0,dt,n,words", [(0.0, -1e-3, 100, "dt must be > 0"), (0.0, 0.0, 10, "dt must be > 0"),
                                           (0.0, float("nan"), 10, "dt must be finite"),
                                           (float("inf"), 1e-3, 10, "t0 must be finite"),
                                           (0.0, 1e-3, 1, "n must be an integer >= 2"),
                                           (0.0, 1e-3, 10.5, "n must be an integer >= 2"),
                                           (0.0, 1e-5, 2**53 + 1, "at most 2\\*\\*53")])
def test_a_grid_described_by_hand_is_checked(t0, dt, n, words):
    """A UniformGrid holds no samples for the array checks to see: its own fields are checked."""
    with pytest.raises(AnalysisError, match=words):
        UniformGrid(t0, dt, n)
