"""The exact modal integrator against a dense matrix-exponential reference; the z-system path."""

import numpy as np
import pytest

import febeam
from febeam.signals import ComplexFrequency, Sampled, ToneBurst
from febeam.transient import ExactModal, Integrator, Output, PointForce, Solution, simulate, time_grid
from febeam.transient.reference import expm_reference

REL = 1e-9


class _Capture(Integrator):
    name = "capture"

    def solve(self, problem):
        self.problem = problem
        return Solution(np.zeros((problem.n_t, problem.n_out)))


def reference(system, loads, t, **kw):
    cap = _Capture()
    simulate(system, loads, t, method=cap, **kw)
    return expm_reference(cap.problem)


def rel_err(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


def two_dof():
    return febeam.chain([2.0, 0.5], [600.0, 3000.0], [4.0, 0.4])  # Table 8: non-proportional C


@pytest.mark.parametrize("signal", [ToneBurst(1.0, 15.4, 6, 0.7869), ComplexFrequency(1.0, 86.95, 0.7131)])
def test_two_dof_non_proportional_against_expm(signal):
    sys_ = two_dof()
    assert sys_.damping is None  # general C: the complex-mode path
    t = time_grid(3.0, 7e-3)  # burst edges fall inside steps
    outs = [Output("x2"), Output("x1", "velocity"), Output("x2", "acceleration")]
    r = simulate(sys_, PointForce(signal, at="x2"), t, outputs=outs)
    Y = reference(sys_, PointForce(signal, at="x2"), t, outputs=outs)
    assert r.counters["modal_path"] == "state-space"
    for k, name in enumerate(r.names):
        assert rel_err(r[name], Y[:, k]) < REL, name


def test_two_dof_rayleigh_and_initial_conditions_against_expm():
    sys_ = febeam.chain([2.0, 0.5], [600.0, 3000.0]).with_rayleigh(0.3, 2e-4)
    t = time_grid(2.0, 1e-2)
    load = PointForce(ToneBurst(2.0, 80.0, 10, 0.5), at="x2")
    kw = dict(outputs=["x1", Output("x2", "velocity")], x0=[1e-3, -2e-3], v0=[0.05, 0.0])
    r = simulate(sys_, load, t, **kw)
    Y = reference(sys_, load, t, **kw)
    assert r.counters["modal_path"] == "proportional"
    assert rel_err(r["x1_displacement"], Y[:, 0]) < REL
    assert rel_err(r["x2_velocity"], Y[:, 1]) < REL


def test_coarse_beam_tip_force_against_expm():
    beam = febeam.Beam.rectangular(0.132, 20.32e-3, 2.03e-3, 68e9, 2700, n_elements=3)
    sys_, _ = febeam.rayleigh_for_modes(beam.system(), [1, 2], [0.0036, 0.0036])
    t = time_grid(0.1, 1e-4)
    load = PointForce(ToneBurst(1.0, 565.0, 8, 1.9), at="tip")
    r = simulate(sys_, load, t, method=ExactModal(n_modes=sys_.n_dof))
    Y = reference(sys_, load, t)
    assert rel_err(r["tip_displacement"], Y[:, 0]) < REL


def test_sampled_load_first_order_hold_against_expm():
    sys_ = two_dof()
    t = time_grid(1.0, 5e-3)
    vals = np.random.default_rng(2).normal(size=t.size)
    load = PointForce(Sampled(t, vals), at="x1")
    r = simulate(sys_, load, t, outputs=["x2"])
    Y = reference(sys_, load, t, outputs=["x2"])
    assert rel_err(r["x2_displacement"], Y[:, 0]) < REL


def test_static_correction_rescues_a_force_near_the_clamp():
    beam = febeam.Beam.rectangular(0.132, 20.32e-3, 2.03e-3, 68e9, 2700, n_elements=40)
    sys_, _ = febeam.rayleigh_for_modes(beam.system(), [1, 2], [0.0036, 0.0036])
    t = time_grid(0.05, 1e-5)
    load = PointForce(ToneBurst(1.0, 565.0, 8, 0.0), at=0.0132)
    ref = simulate(sys_, load, t, method=ExactModal(n_modes=60), outputs=[0.0132])
    with_c = simulate(sys_, load, t, method=ExactModal(n_modes=3), outputs=[0.0132])
    without = simulate(sys_, load, t, method=ExactModal(n_modes=3, static_correction=False), outputs=[0.0132])
    name = with_c.names[0]
    e_with, e_without = rel_err(with_c[name], ref[name]), rel_err(without[name], ref[name])
    assert e_with < 1e-3 < e_without
    assert e_with < e_without / 100


def test_z_system_equals_exp_times_x():
    sys_ = febeam.sdof(1.0, 1e4, 10.0)
    t = time_grid(1.0, 1e-4)
    F = ComplexFrequency(1.0, 99.87, 5.0)
    for method in ("exact", "newmark"):
        x = simulate(sys_, PointForce(F, at="x1"), t, method=method, outputs=["x1"])["x1_displacement"]
        z = simulate(sys_, PointForce(F, at="x1"), t, method=method, outputs=["x1"], shift=5.0)
        assert z.shift == 5.0
        # exact: identical up to round-off; Newmark on the z-system is a different discretisation (O(dt^2))
        tol = 1e-10 if method == "exact" else 2e-4
        assert rel_err(z["x1_displacement"], np.exp(5.0 * t) * x) < tol


def test_z_system_on_a_long_record_stays_finite():
    # x(t) underflows relative to its start as e^{-wi t}; z stays O(t) and representable.
    sys_ = febeam.sdof(1.0, 1e4, 10.0)
    t = time_grid(200.0, 1e-3)
    wr = np.sqrt(1e4 - 25.0)
    z = simulate(sys_, PointForce(ComplexFrequency(1.0, wr, 5.0), at="x1"), t, outputs=["x1"], shift=5.0)
    zz = z["x1_displacement"]
    assert np.all(np.isfinite(zz))
    # undamped resonance in z: amplitude grows linearly, t / (2 m wr) at the end (wr* = 99.87)
    assert np.abs(zz[-2000:]).max() == pytest.approx(200.0 / (2 * wr), rel=1e-3)
