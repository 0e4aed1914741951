"""Invariants of the beam builder and the modal solvers over random beams (hypothesis)."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from febeam import Beam, PointMass, modes

SUPPORTS = ("clamped", "pinned", "sliding", "free")
RIGID = {("free", "free"): 2, ("sliding", "free"): 1, ("free", "sliding"): 1, ("pinned", "free"): 1,
         ("free", "pinned"): 1, ("sliding", "sliding"): 1}

beams = st.builds(
    lambda L, b, h, E, rho, n, left, right, mass: Beam.rectangular(
        L, b, h, E, rho, n_elements=n, supports=(left, right), mass=mass
    ),
    L=st.floats(0.01, 10.0),
    b=st.floats(1e-3, 0.5),
    h=st.floats(1e-4, 0.1),
    E=st.floats(1e6, 4e11),
    rho=st.floats(10.0, 2e4),
    n=st.integers(2, 30),
    left=st.sampled_from(SUPPORTS),
    right=st.sampled_from(SUPPORTS),
    mass=st.sampled_from(("consistent", "lumped")),
)

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(beams)
def test_k_symmetric_psd_with_the_expected_nullity_and_m_spd(beam):
    s = beam.system()
    K, M = s.dense("K"), s.dense("M")
    np.testing.assert_allclose(K, K.T, rtol=0, atol=1e-13 * np.abs(K).max())
    np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-13 * np.abs(M).max())
    d = 1 / np.sqrt(np.diag(K))
    ev = np.linalg.eigvalsh(d[:, None] * K * d[None, :])
    assert ev.min() > -1e-11
    assert int(np.sum(ev < 1e-9 / beam.n_elements**4)) == RIGID.get(beam.supports, 0)
    dm = 1 / np.sqrt(np.diag(M))
    assert np.linalg.eigvalsh(dm[:, None] * M * dm[None, :]).min() > 0


@SETTINGS
@given(beams)
def test_modes_are_m_orthonormal_and_count_the_rigid_ones(beam):
    s = beam.system()
    n = max(1, min(6, s.n_dof - 3))
    res = modes(s, n)
    G = res.shapes.T @ (s.M @ res.shapes)
    assert np.abs(G - np.eye(n)).max() < 1e-9
    assert res.n_rigid == min(n, RIGID.get(beam.supports, 0))
    assert np.all(np.diff(res.omega) >= 0)
    np.testing.assert_array_equal(res.omega[: res.n_rigid], 0.0)
    assert np.all(res.omega[res.n_rigid :] > 0)


@SETTINGS
@given(beams, st.floats(1e-6, 10.0), st.integers(0, 30))
def test_free_free_mass_is_rho_a_l_plus_point_masses(beam, m_point, node):
    beam = beam.replace(supports=("free", "free"))
    x = beam.length * min(node, beam.n_elements) / beam.n_elements
    beam = beam.replace(point_masses=(PointMass(x, m_point),))
    s = beam.system()
    expected = beam.rho * beam.A * beam.length + m_point
    assert abs(s.translational_mass - expected) <= 1e-12 * expected
    r = s.base_influence
    assert abs(r @ (s.M @ r) - expected) <= 1e-12 * expected


@SETTINGS
@given(beams)
def test_frequencies_scale_with_sqrt_e_over_rho(beam):
    """Dimensional analysis: omega ~ sqrt(E / rho) at fixed geometry."""
    s = beam.system()
    n = max(1, min(4, s.n_dof - 3))
    w = modes(s, n).omega
    w2 = modes(beam.replace(E=4 * beam.E, rho=beam.rho / 4).system(), n).omega
    np.testing.assert_allclose(w2, 4 * w, rtol=1e-9, atol=1e-9 * w.max())
