"""Natural frequencies of Euler–Bernoulli beams against the continuous theory.

The reference roots beta_n L are found here, independently of febeam, from the
boundary-value problem EI w'''' = rho A omega^2 w on 0 <= x <= L: the general
solution is written in the well-conditioned basis

    W(xi) = a cos(l xi) + b sin(l xi) + c exp(-l xi) + d exp(-l (1 - xi)),

each end condition gives two rows of a 4x4 matrix, and the roots of its
determinant are bracketed on a grid and polished with scipy.optimize.brentq.
The solver itself is checked against the tabulated roots of REFERENCES.md and
against the classical closed-form frequency equations.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from scipy.optimize import brentq

from febeam import Beam, PointMass, modes

# beta_n L from /work/shared/REFERENCES.md (independent of the code).
TABLE = {
    ("clamped", "free"): [1.875104068711961, 4.694091132974174, 7.854757438237613, 10.995540734875465],
    ("pinned", "pinned"): [np.pi, 2 * np.pi, 3 * np.pi, 4 * np.pi],
    ("clamped", "clamped"): [4.730040744862704, 7.853204624095838, 10.995607838001671, 14.137165491257464],
    ("free", "free"): [4.730040744862704, 7.853204624095838, 10.995607838001671, 14.137165491257464],
    ("clamped", "pinned"): [3.926602312047919, 7.068582745628732, 10.21017612281303, 13.351768777754094],
}

# Number of rigid-body modes each support pair leaves.
RIGID = {
    ("free", "free"): 2,
    ("sliding", "free"): 1,
    ("free", "sliding"): 1,
    ("pinned", "free"): 1,
    ("free", "pinned"): 1,
    ("sliding", "sliding"): 1,
}

SUPPORTS = ("clamped", "pinned", "sliding", "free")
ALL_PAIRS = list(itertools.product(SUPPORTS, SUPPORTS))

# Aluminium cantilever of the paper (Table 2).
AL = dict(length=0.132, b=20.32e-3, h=2.03e-3, E=68e9, rho=2700.0)


def _rows(l: float, xi: float) -> np.ndarray:
    """Rows k = 0..3: d^k W / d xi^k / l^k of the four basis functions at xi."""
    c, s = np.cos(l * xi), np.sin(l * xi)
    e1, e2 = np.exp(-l * xi), np.exp(-l * (1.0 - xi))
    return np.array(
        [
            [c, s, e1, e2],
            [-s, c, -e1, e2],
            [-c, -s, e1, e2],
            [s, -c, -e1, e2],
        ]
    )


# Derivative orders that vanish at a support.
_BC = {"clamped": (0, 1), "pinned": (0, 2), "sliding": (1, 3), "free": (2, 3)}


def _det(l: float, left: str, right: str, mu: float = 0.0, j: float = 0.0) -> float:
    """Frequency determinant; mu = M_tip/(rho A L), j = J_tip/(rho A L^3) at a free right end."""
    R0, R1 = _rows(l, 0.0), _rows(l, 1.0)
    rows = [R0[k] for k in _BC[left]]
    if mu or j:
        assert right == "free"
        # Hamilton's principle at x = L: EI w'' = omega^2 J w',  EI w''' = -omega^2 M_t w.
        rows.append(R1[2] - j * l**3 * R1[1])
        rows.append(R1[3] + mu * l * R1[0])
    else:
        rows += [R1[k] for k in _BC[right]]
    return float(np.linalg.det(np.array(rows)))


def roots(left: str, right: str, count: int = 4, mu: float = 0.0, j: float = 0.0) -> np.ndarray:
    """The first ``count`` positive roots beta L of the frequency equation."""
    grid = np.arange(0.05, 40.0, 0.005)
    vals = np.array([_det(l, left, right, mu, j) for l in grid])
    out = []
    for a, b, fa, fb in zip(grid[:-1], grid[1:], vals[:-1], vals[1:]):
        if fa == 0.0:
            out.append(a)
        elif fa * fb < 0:
            out.append(brentq(_det, a, b, args=(left, right, mu, j), xtol=1e-15, rtol=1e-15))
        if len(out) == count:
            break
    return np.array(out)


def fe_beta_l(beam: Beam, count: int = 4) -> tuple[np.ndarray, int]:
    """beta L of the first ``count`` elastic FE modes, and the number of rigid modes."""
    res = modes(beam.system(), count + 2)
    el = res.omega[res.n_rigid : res.n_rigid + count]
    scale = np.sqrt(beam.EI / (beam.rhoA * beam.length**4))
    return np.sqrt(el / scale), res.n_rigid


# ------------------------------------------------------- the reference solver
@pytest.mark.parametrize("pair", list(TABLE))
def test_reference_solver_reproduces_the_table(pair):
    np.testing.assert_allclose(roots(*pair), TABLE[pair], rtol=1e-12)


CLOSED_FORMS = {
    # pair: characteristic function of l whose roots are beta L
    ("clamped", "free"): lambda l: np.cos(l) * np.cosh(l) + 1,
    ("clamped", "clamped"): lambda l: np.cos(l) * np.cosh(l) - 1,
    ("clamped", "pinned"): lambda l: np.tan(l) - np.tanh(l),
    ("pinned", "free"): lambda l: np.tan(l) - np.tanh(l),
    ("sliding", "free"): lambda l: np.tan(l) + np.tanh(l),
    ("clamped", "sliding"): lambda l: np.tan(l) + np.tanh(l),
    ("sliding", "sliding"): lambda l: np.sin(l),
    ("sliding", "pinned"): lambda l: np.cos(l),
}


@pytest.mark.parametrize("pair", list(CLOSED_FORMS))
def test_reference_solver_satisfies_the_classical_frequency_equations(pair):
    f = CLOSED_FORMS[pair]
    for l in roots(*pair):
        assert brentq(f, l - 1e-3, l + 1e-3, xtol=1e-15) == pytest.approx(l, abs=1e-11)


# ------------------------------------------------------- FE against theory
@pytest.mark.parametrize("pair", ALL_PAIRS, ids=lambda p: "-".join(p))
def test_beta_l_with_40_elements(pair):
    """Modes 1-2 within 1e-6 (relative) with 40 elements, modes 1-4 with 80, for every support pair."""
    ref = roots(*pair)
    beam = Beam.rectangular(**AL, n_elements=40, supports=pair)
    got, n_rigid = fe_beta_l(beam)
    assert n_rigid == RIGID.get(pair, 0)
    np.testing.assert_allclose(got[:2], ref[:2], rtol=1e-6)
    got80, _ = fe_beta_l(beam.refined(80))
    np.testing.assert_allclose(got80, ref, rtol=1e-6)


@pytest.mark.parametrize("pair", list(TABLE))
def test_table_pairs_directly(pair):
    """The tabulated roots, without going through the reference solver."""
    got, _ = fe_beta_l(Beam.rectangular(**AL, n_elements=40, supports=pair), 2)
    np.testing.assert_allclose(got, TABLE[pair][:2], rtol=1e-6)
    got, _ = fe_beta_l(Beam.rectangular(**AL, n_elements=80, supports=pair), 4)
    np.testing.assert_allclose(got, TABLE[pair], rtol=1e-6)


def test_analytic_frequency_formula():
    beam = Beam.rectangular(**AL)
    # omega = (beta L)^2 sqrt(EI / (rho A L^4)), evaluated by hand for the aluminium beam
    EI = 68e9 * 20.32e-3 * 2.03e-3**3 / 12
    rhoA = 2700 * 20.32e-3 * 2.03e-3
    expected = 1.875104068711961**2 * np.sqrt(EI / (rhoA * 0.132**4))
    assert beam.analytic_frequency(1.875104068711961) == pytest.approx(expected, rel=1e-14)
    # REFERENCES.md: omega_1 = 593.4 rad/s
    assert expected == pytest.approx(593.4, abs=0.05)


def test_consistent_mass_converges_from_above_and_monotonically():
    beam = Beam.rectangular(**AL)
    ref = np.array([beam.analytic_frequency(x) for x in TABLE[("clamped", "free")]])
    prev = None
    for n in (4, 8, 16, 32, 64):  # nested meshes: Rayleigh-Ritz gives monotone decrease
        w = modes(beam.refined(n).system(), 4).omega
        assert np.all(w > ref)
        if prev is not None:
            assert np.all(w < prev)
        prev = w
    for n in (5, 7, 11, 13):  # any mesh lies above the exact value
        assert np.all(modes(beam.refined(n).system(), 4).omega > ref)


def test_lumped_mass_converges_from_below():
    beam = Beam.rectangular(**AL, mass="lumped")
    ref = np.array([beam.analytic_frequency(x) for x in TABLE[("clamped", "free")][:3]])
    for n in (8, 16, 32, 64):
        assert np.all(modes(beam.refined(n).system(), 3).omega < ref)


# ------------------------------------------------------- tip mass and rotary inertia
@pytest.mark.parametrize("mu", [0.2, 1.0, 5.0])
def test_tip_mass_frequency_equation(mu):
    """Cantilever with a tip mass: 1 + cos cosh + mu l (cos sinh - sin cosh) = 0, solved here."""

    def f(l):  # the equation of REFERENCES.md divided by cosh l (same roots, bounded)
        return 1 / np.cosh(l) + np.cos(l) + mu * l * (np.cos(l) * np.tanh(l) - np.sin(l))

    grid = np.arange(0.05, 20, 0.001)
    v = f(grid)
    idx = np.flatnonzero(v[:-1] * v[1:] < 0)[:4]
    ref = np.array([brentq(f, grid[i], grid[i + 1], xtol=1e-15) for i in idx])
    # the determinant solver agrees with the textbook equation
    np.testing.assert_allclose(roots("clamped", "free", 4, mu=mu), ref, rtol=1e-11)
    beam = Beam.rectangular(**AL, n_elements=80)
    beam = beam.with_point_mass(beam.length, mu * beam.beam_mass)
    got, _ = fe_beta_l(beam, 4)
    np.testing.assert_allclose(got, ref, rtol=1e-6)


@pytest.mark.parametrize("j", [1e-3, 1e-2])
def test_tip_rotary_inertia(j):
    """Rotary inertia J at the tip lowers every frequency, as the boundary-value problem predicts."""
    mu = 0.5
    base = Beam.rectangular(**AL, n_elements=80)
    m_t = mu * base.beam_mass
    J = j * base.rhoA * base.length**3
    plain, _ = fe_beta_l(base.with_point_mass(base.length, m_t), 4)
    rotary, _ = fe_beta_l(base.with_point_mass(base.length, m_t, J), 4)
    assert np.all(rotary < plain)
    np.testing.assert_allclose(rotary, roots("clamped", "free", 4, mu=mu, j=j), rtol=1e-6)


def test_point_mass_at_interior_node_lowers_frequencies():
    beam = Beam.rectangular(**AL, n_elements=40, supports=("pinned", "pinned"))
    bare = modes(beam.system(), 4).omega
    loaded = modes(beam.with_point_mass(beam.length / 2, 0.1 * beam.beam_mass).system(), 4).omega
    # the symmetric modes (1, 3) drop, the antisymmetric ones (node at midspan) do not move
    assert loaded[0] < bare[0] * 0.99 and loaded[2] < bare[2] * 0.99
    np.testing.assert_allclose(loaded[[1, 3]], bare[[1, 3]], rtol=1e-9)


def test_general_section_matches_rectangular():
    r = Beam.rectangular(**AL)
    g = Beam(length=AL["length"], E=AL["E"], rho=AL["rho"], A=r.A, I=r.I)
    np.testing.assert_allclose(modes(g.system(), 4).omega, modes(r.system(), 4).omega, rtol=1e-13)
    assert r.A == pytest.approx(AL["b"] * AL["h"]) and r.I == pytest.approx(AL["b"] * AL["h"] ** 3 / 12)


def test_point_mass_class_is_frozen():
    pm = PointMass(0.1, 0.01)
    with pytest.raises(AttributeError):
        pm.mass = 1.0  # type: ignore[misc]
