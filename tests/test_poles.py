"""Complex poles against closed forms, the paper's Table 8 and an independent companion-matrix solve.

Paper convention (eq. 2-24): omega* = omega_r* + i omega_i*, s = -omega_i* + i omega_r*.
"""

from __future__ import annotations

import numpy as np
import pytest

from febeam import AnalysisError, Beam, PoleResult, chain, modes, poles, sdof, with_modal_damping

AL = dict(length=0.132, b=20.32e-3, h=2.03e-3, E=68e9, rho=2700.0)


def companion_poles(system):
    """Poles with Im s > 0 from the companion matrix [[0, I], [-M^-1 K, -M^-1 C]] (numpy.linalg.eig),
    sorted by Im s; written independently of febeam's pencil."""
    M, K, C = system.dense("M"), system.dense("K"), system.dense("C")
    n = len(M)
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ C]])
    s = np.linalg.eigvals(A)
    s = s[s.imag > 0]
    return s[np.argsort(s.imag)]


def qep_residual(system, s, x):
    """Relative residual of (s^2 M + s C + K) x = 0."""
    M, K, C = system.M, system.K, system.damping_matrix()
    r = s * s * (M @ x) + s * (C @ x) + K @ x
    size = abs(s) ** 2 * np.linalg.norm(M @ x) + abs(s) * np.linalg.norm(C @ x) + np.linalg.norm(K @ x)
    return np.linalg.norm(r) / size


# -------------------------------------------------------------- the paper's systems
def test_two_dof_poles_to_the_papers_four_decimals():
    """Table 8 / REFERENCES.md: 15.4089 + 0.7869i and 86.9528 + 0.7131i; undamped 15.4283, 86.9596."""
    s = chain([2, 0.5], [600, 3000], [4, 0.4])
    p = poles(s)
    assert p.method == "state-space"
    np.testing.assert_allclose(p.omega_r, [15.4089, 86.9528], atol=5e-5)
    np.testing.assert_allclose(p.omega_i, [0.7869, 0.7131], atol=5e-5)
    np.testing.assert_allclose(modes(s).omega, [15.4283, 86.9596], atol=5e-5)
    ref = companion_poles(s)
    np.testing.assert_allclose(p.s, ref, rtol=1e-12)
    for j in range(2):
        assert qep_residual(s, p.s[j], p.shapes[:, j]) < 1e-13


def test_sdof_optimal_decay_exponent():
    """Table 1 with c = 10 (the misprint resolved): omega_i* = c / 2m = 5, omega_r* = sqrt(k/m - 25) = 99.87."""
    p = poles(sdof(1.0, 1e4, 10.0))
    assert p.omega_i[0] == pytest.approx(5.0, rel=1e-13)
    assert p.omega_r[0] == pytest.approx(np.sqrt(1e4 - 25.0), rel=1e-13)
    assert p.omega_r[0] == pytest.approx(99.87, abs=0.005)
    assert p.zeta[0] == pytest.approx(0.05, rel=1e-13)
    assert p.omega_n[0] == pytest.approx(100.0, rel=1e-13)
    m = p.mode(1)
    assert m == {"mode": 1, "omega_n": pytest.approx(100.0), "zeta": pytest.approx(0.05),
                 "omega_r": pytest.approx(99.8749, abs=1e-4), "omega_i": pytest.approx(5.0)}


def test_overdamped_sdof_reports_the_slower_real_pole():
    m, k, c = 1.0, 1e4, 300.0  # zeta = 1.5
    wn, z = 100.0, 1.5
    p = poles(sdof(m, k, c))
    assert p.omega_r[0] == 0.0 and bool(p.overdamped[0])
    assert p.omega_i[0] == pytest.approx(wn * (z - np.sqrt(z * z - 1)), rel=1e-12)
    assert p.zeta[0] >= 1.0


def test_undamped_system_has_real_poles_on_the_axis():
    p = poles(chain([2, 0.5], [600, 3000]))
    np.testing.assert_array_equal(p.omega_i, 0.0)
    np.testing.assert_array_equal(p.zeta, 0.0)
    # Closed form of the 2x2 problem: m1 m2 w^4 - (m1 k2 + m2 (k1 + k2)) w^2 + k1 k2 = 0.
    m1, m2, k1, k2 = 2.0, 0.5, 600.0, 3000.0
    w2 = np.sort(np.roots([m1 * m2, -(m1 * k2 + m2 * (k1 + k2)), k1 * k2]).real)
    np.testing.assert_allclose(p.omega_r, np.sqrt(w2), rtol=1e-12)
    np.testing.assert_allclose(p.omega_r, [15.4283, 86.9596], atol=5e-5)  # Table 8 (REFERENCES.md)


# -------------------------------------------------------------- proportional damping
@pytest.mark.parametrize("alpha, beta", [(0.5, 0.0), (0.0, 2e-6), (1.2, 1e-6)])
def test_proportional_poles_equal_closed_form(alpha, beta):
    """Rayleigh: s_j = -zeta_j w_j + i w_j sqrt(1 - zeta_j^2), zeta_j = alpha / 2w_j + beta w_j / 2."""
    beam = Beam.rectangular(**AL, n_elements=40)
    s = beam.system().with_rayleigh(alpha, beta)
    w = modes(s, 5).omega
    z = alpha / (2 * w) + beta * w / 2
    p = poles(s, 5)
    assert p.method == "proportional"
    np.testing.assert_allclose(p.s, -z * w + 1j * w * np.sqrt(1 - z**2), rtol=1e-13)
    np.testing.assert_allclose(p.zeta, z, rtol=1e-13)
    np.testing.assert_allclose(p.omega_i, alpha / 2 + beta * w**2 / 2, rtol=1e-13)


@pytest.mark.parametrize("n_el", [40, 600])  # dense QZ path; sparse shift-invert path (1200 DOFs)
def test_general_path_equals_proportional_shortcut_on_rayleigh_damping(n_el):
    s = Beam.rectangular(**AL, n_elements=n_el).system().with_rayleigh(0.5, 1e-6)
    prop = poles(s, 6, method="proportional")
    gen = poles(s, 6, method="state-space")
    assert gen.method == "state-space"
    # Dense QZ is accurate to |ds| ~ eps * (spectral radius) ~ 1e-8 |s_1| at 40 elements; the sparse path
    # factorises K (cond ~ n^4) and loses more: ~3e-7 |s_1| at 600 elements.
    tol = 1e-8 if n_el == 40 else 2e-6
    assert np.all(np.abs(gen.s - prop.s) <= tol * np.abs(prop.s))
    np.testing.assert_allclose(gen.zeta, prop.zeta, rtol=tol * 2 / prop.zeta.min())


def test_overdamped_high_modes_do_not_displace_the_lowest_ones():
    """beta = 1e-6 s overdamps every mode above 2e6 rad/s (a 40-element beam has many): the lowest
    poles must still be modes 1, 2, 3, ... (regression: they used to be sorted after omega_r = 0)."""
    s = Beam.rectangular(**AL, n_elements=40).system().with_rayleigh(0.5, 1e-6)
    w = modes(s, 4).omega
    for method in ("state-space", "proportional"):
        p = poles(s, 4, method=method)
        np.testing.assert_allclose(p.omega_n if method == "proportional" else np.abs(p.s), w, rtol=1e-8)
    full = poles(s, method="proportional")
    osc = ~full.overdamped
    assert np.all(osc[: osc.sum()]) and full.overdamped.sum() > 0  # oscillating first, overdamped last
    assert np.all(np.diff(full.omega_r[osc]) > 0)


def test_modal_damping_poles():
    s = with_modal_damping(chain([2, 0.5, 1.0], [600, 3000, 800]), [0.02, 0.05])
    p = poles(s)
    assert p.method == "proportional"
    np.testing.assert_allclose(p.zeta, [0.02, 0.05, 0.05], rtol=1e-12)
    g = poles(s, method="state-space")
    np.testing.assert_allclose(g.s, p.s, rtol=1e-10)
    np.testing.assert_allclose(g.s, companion_poles(s), rtol=1e-10)


# -------------------------------------------------------------- non-proportional damping
def _beam_with_tip_dashpot(n_el, c_tip=0.05):
    s = Beam.rectangular(**AL, n_elements=n_el).system().with_rayleigh(0.3, 5e-7)
    C = s.dense("C") if s.n_dof <= 1000 else s.C.toarray()
    C[s.dof(f"w{n_el}"), s.dof(f"w{n_el}")] += c_tip  # a dashpot at the tip [N s/m]
    return s.with_damping(C)


def test_non_proportional_beam_poles_against_companion_matrix():
    s = _beam_with_tip_dashpot(20)
    assert s.damping is None
    p = poles(s, 6)
    assert p.method == "state-space"
    ref = companion_poles(s)[:6]
    # both are dense eigensolves, each accurate to ~eps * (spectral radius) in s
    assert np.all(np.abs(p.s - ref) <= 1e-9 * np.abs(ref))
    for j in range(6):
        assert qep_residual(s, p.s[j], p.shapes[:, j]) < 1e-8
    # the tip dashpot makes the damping non-proportional: it is not the Rayleigh value any more
    w = modes(s, 6).omega
    assert np.all(p.omega_i > 0.3 / 2 + 5e-7 * w**2 / 2)


def test_non_proportional_chain_against_determinant_roots():
    """A 3-mass chain with one dashpot: det(-w^2 M + i w C + K) = 0 at every returned pole."""
    s = chain([1.0, 2.0, 0.5], [1e3, 2e3, 5e2], [0.0, 3.0, 0.0])
    p = poles(s)
    M, C, K = s.dense("M"), s.dense("C"), s.dense("K")
    for w in p.omega:
        D = -(w**2) * M + 1j * w * C + K
        sv = np.linalg.svd(D, compute_uv=False)
        assert sv[-1] / sv[0] < 1e-12
    np.testing.assert_allclose(p.s, companion_poles(s), rtol=1e-12)


def test_sparse_state_space_path_finds_the_lowest_poles():
    """1020 DOFs: sparse shift-invert through the beam's static solver. The poles lie next to the
    undamped modes, in order, and are mesh-converged: the same beam on twice the elements gives the
    same lowest pole (the FE error of omega_1 at 510 elements is ~1e-14). A residual of the assembled
    QEP is no measure here: it weighs the round-off of K x (cond K ~ n^4), not the pole's error."""
    s = _beam_with_tip_dashpot(510)
    p = poles(s, 5)
    w = modes(s, 6).omega
    np.testing.assert_allclose(np.abs(p.s), w[:5], rtol=1e-3)
    assert np.all(np.diff(p.omega_r) > 0)
    fine = poles(_beam_with_tip_dashpot(1020), 2)
    # omega_r to 1e-6; omega_i (a small number, 7 rad/s) carries the round-off of the
    # stiffness-proportional part of C, applied as an assembled matrix, to ~1e-5.
    np.testing.assert_allclose(fine.omega_r, p.omega_r[:2], rtol=1e-6)
    np.testing.assert_allclose(fine.omega_i, p.omega_i[:2], rtol=1e-5)


# -------------------------------------------------------------- result object and validation
def test_result_is_deterministic_frozen_and_readable():
    s = chain([2, 0.5], [600, 3000], [4, 0.4])
    a, b = poles(s), poles(s)
    np.testing.assert_array_equal(a.omega, b.omega)
    np.testing.assert_array_equal(a.shapes, b.shapes)
    assert isinstance(a, PoleResult)
    with pytest.raises(AttributeError):
        a.zeta = np.zeros(2)  # type: ignore[misc]
    np.testing.assert_allclose(a.s, -a.omega_i + 1j * a.omega_r)
    np.testing.assert_allclose(a.omega, a.omega_r + 1j * a.omega_i)
    assert "15.4089+0.7869i" in repr(a) and "state-space" in repr(a)
    np.testing.assert_allclose(np.abs(a.shapes).max(axis=0), 1.0)


@pytest.mark.parametrize(
    "kw, pattern",
    [
        (dict(method="qz"), r"method must be one of 'auto', 'proportional', 'state-space', got 'qz'"),
        (dict(n=0), r"n must be an integer >= 1, got 0"),
        (dict(n=3), r"n must be at most the number of DOFs \(2\), got 3"),
        (dict(method="proportional"), r"method='proportional' needs Rayleigh or modal damping"),
    ],
)
def test_validation(kw, pattern):
    with pytest.raises(AnalysisError, match=pattern):
        poles(chain([2, 0.5], [600, 3000], [4, 0.4]), **kw)


def test_mode_index_validation():
    with pytest.raises(AnalysisError, match=r"mode must be in 1..2, got 3"):
        poles(chain([2, 0.5], [600, 3000], [4, 0.4])).mode(3)


def test_free_free_returns_n_elastic_poles_on_both_paths():
    """Rigid-body modes have no pole: asking for 4 poles of a free-free beam gives its 4 elastic modes."""
    from febeam import Beam

    b = Beam.rectangular(0.132, 20.32e-3, 2.03e-3, 68e9, 2700, n_elements=20, supports=("free", "free"))
    s = b.system().with_rayleigh(2.0, 1e-7)
    prop = poles(s, 4)
    gen = poles(s, 4, method="state-space")
    assert prop.n_modes == gen.n_modes == 4
    np.testing.assert_allclose(gen.omega_r, prop.omega_r, rtol=1e-8)
    np.testing.assert_allclose(gen.omega_i, prop.omega_i, rtol=1e-6)
    # Elastic free-free modes: beta_1 L = 4.730040744862704 (REFERENCES.md).
    assert prop.omega_undamped[0] == pytest.approx(b.analytic_frequency(4.730040744862704), rel=1e-5)


def test_large_beam_general_path_keeps_low_poles_accurate():
    """Above the dense limit the state-space path must not lose accuracy through a factorisation of K.

    Mass-proportional damping given as a general C: its poles are known exactly from the
    proportional path (omega_i* = alpha / 2 for every mode).
    """
    from febeam import Beam

    b = Beam.rectangular(0.132, 20.32e-3, 2.03e-3, 68e9, 2700, n_elements=3000)
    ray = b.system().with_rayleigh(3.0, 0.0)
    general = ray.with_damping(ray.C)  # same matrix, no damping law attached
    exact = poles(ray, 3)
    got = poles(general, 3)
    assert got.method == "state-space"
    np.testing.assert_allclose(got.omega_r, exact.omega_r, rtol=1e-9)
    np.testing.assert_allclose(got.omega_i, 1.5, rtol=1e-6)  # alpha / 2


@pytest.mark.parametrize("n", [1, 2, 3])
def test_free_free_beam_gives_exactly_n_poles(n):
    from febeam import Beam

    b = Beam.rectangular(0.132, 20.32e-3, 2.03e-3, 68e9, 2700, n_elements=20, supports=("free", "free"))
    s = b.system().with_rayleigh(2.0, 1e-7)
    assert poles(s, n).n_modes == n == poles(s, n, method="state-space").n_modes
