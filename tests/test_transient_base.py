"""Base excitation, point forces between nodes, outputs along the beam."""

import numpy as np
import pytest

import febeam
from febeam.errors import AnalysisError
from febeam.excitation.signals import Harmonic, ToneBurst
from febeam.transient import BaseExcitation, NodalLoad, Output, PointForce, position_vector, simulate, time_grid


def al_beam(n=10, E=68e9):
    beam = febeam.Beam.rectangular(0.132, 20.32e-3, 2.03e-3, E, 2700, n_elements=n)
    return febeam.rayleigh_for_modes(beam.system(), [1, 2], [0.0036, 0.0036])[0]


def test_a_very_stiff_beam_follows_its_support():
    sys_ = al_beam(E=68e9 * 1e6)  # omega_1 ~ 6e5 rad/s against a 50 rad/s base motion
    t = time_grid(0.2, 1e-4)
    base = BaseExcitation(Harmonic(2.0, 50.0), kind="acceleration")
    r = simulate(sys_, base, t, outputs=[Output("tip", "displacement", "absolute"), Output("tip", "displacement")])
    ub = base.motion(t)[0]
    # u_b = 2/50^2 (t*50 - sin(50 t)) from rest; relative motion ~ (omega/omega_1)^2 of it
    assert np.allclose(ub, 2.0 / 2500 * (50 * t - np.sin(50 * t)), atol=1e-15)
    assert np.abs(r["tip_absolute_displacement"] - ub).max() < 1e-6 * np.abs(ub).max()
    assert np.abs(r["tip_displacement"]).max() < 1e-6 * np.abs(ub).max()


@pytest.mark.parametrize("method", ["exact", "newmark"])
def test_base_acceleration_equals_the_inertial_load(method):
    sys_ = al_beam()
    t = time_grid(0.05, 2e-5)
    a_b = ToneBurst(9.81, 565.0, 8, 1.9)
    r1 = simulate(sys_, BaseExcitation(a_b), t, method=method, outputs=["tip"])
    r2 = simulate(sys_, NodalLoad(a_b, -(sys_.M @ sys_.base_influence)), t, method=method, outputs=["tip"])
    # the recorded load is the base acceleration (the exact method evaluates the closed form on the grid:
    # to the round-off of the phase s t)
    assert np.allclose(r1.load, a_b(t), rtol=0, atol=1e-14 * np.abs(a_b(t)).max())
    assert np.allclose(r1["tip_displacement"], r2["tip_displacement"], rtol=0,
                       atol=1e-12 * np.abs(r2["tip_displacement"]).max())


def test_base_displacement_velocity_and_acceleration_agree():
    sys_ = febeam.sdof(1.0, 1e4, 10.0)
    t = time_grid(0.5, 1e-4)
    w, N = 80.0, 6
    u = ToneBurst(1e-3, w, N)  # displacement: starts and ends with zero value and slope
    rd = simulate(sys_, BaseExcitation(u, "displacement"), t, outputs=[Output("x1", frame="absolute")])
    ra = simulate(sys_, BaseExcitation(u.derivative().derivative(), "acceleration"), t,
                  outputs=[Output("x1", frame="absolute")])
    name = rd.names[0]
    assert np.allclose(rd[name], ra[name], atol=1e-12 * np.abs(ra[name]).max())
    with pytest.raises(AnalysisError, match="jumps"):
        simulate(sys_, BaseExcitation(Harmonic(1.0, 5.0, 0.3), "displacement"), t)


def test_point_force_between_nodes_is_consistent():
    sys_ = al_beam(n=4)
    L = 0.132
    # Hermite interpolation is exact for a cubic deflection that satisfies the clamp: w = x^2 (a - x).
    a = 0.3
    nodes = np.linspace(0, L, 5)
    u = np.zeros(sys_.n_dof)
    for j, xn in enumerate(nodes[1:], start=1):
        u[sys_.dof(f"w{j}")] = xn**2 * (a - xn)
        u[sys_.dof(f"theta{j}")] = 2 * a * xn - 3 * xn**2
    for x in (0.0, 0.01, L / 4, 0.05, L):
        assert position_vector(sys_, x) @ u == pytest.approx(x**2 * (a - x), abs=1e-15)
    # A force at a node equals a unit load on that node's w DOF.
    c = position_vector(sys_, L / 2)
    e = np.zeros(sys_.n_dof)
    e[sys_.dof("w2")] = 1.0
    assert np.allclose(c, e)
    with pytest.raises(AnalysisError, match="position x must lie on the beam"):
        position_vector(sys_, 0.2)


def test_field_output_and_reciprocity():
    sys_ = al_beam(n=8)
    t = time_grid(0.02, 2e-5)
    sig = ToneBurst(1.0, 565.0, 4)
    # Maxwell–Betti: the response at x_b to a force at x_a equals the response at x_a to a force at x_b.
    r_ab = simulate(sys_, PointForce(sig, at=0.03), t, outputs=[0.1])
    r_ba = simulate(sys_, PointForce(sig, at=0.1), t, outputs=[0.03])
    a, b = r_ab[r_ab.names[0]], r_ba[r_ba.names[0]]
    assert np.allclose(a, b, atol=1e-12 * np.abs(a).max())
    rf = simulate(sys_, PointForce(sig, at="tip"), t, outputs=["tip"], field=True)
    assert rf.displacement.shape == (len(t), sys_.n_dof)
    assert np.allclose(rf.displacement @ position_vector(sys_, 0.132), rf["tip_displacement"])
