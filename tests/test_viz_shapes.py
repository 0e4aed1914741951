"""Deflected shapes: Hermite interpolation is exact for cubics, supports read as zero."""

import numpy as np
import pytest

import febeam
from febeam.errors import AnalysisError
from febeam.viz.shapes import nodal_deflection, node_positions, point_deflection_matrix, smooth_deflection


def _beam(supports=("clamped", "free"), n=6):
    return febeam.Beam.rectangular(0.3, 0.02, 0.003, 70e9, 2700, n_elements=n, supports=supports).system()


def _cubic_dofs(system, a, b, c, d):
    """DOF vector of w(x) = a + b x + c x^2 + d x^3 (w and theta = w') on the free DOFs."""
    u = np.zeros(system.n_dof)
    for j, x in enumerate(system.mesh.node_x):
        iw, it = system.mesh.dof_map[j]
        if iw >= 0:
            u[iw] = a + b * x + c * x**2 + d * x**3
        if it >= 0:
            u[it] = b + 2 * c * x + 3 * d * x**2
    return u


def test_smooth_deflection_is_exact_for_a_cubic():
    s = _beam(("free", "free"))
    coef = (1e-3, -2e-2, 0.3, -0.7)
    x, w = smooth_deflection(s, _cubic_dofs(s, *coef), per_element=5)
    a, b, c, d = coef
    np.testing.assert_allclose(w, a + b * x + c * x**2 + d * x**3, rtol=0, atol=1e-15)
    assert len(x) == 6 * 5 + 1 and x[0] == 0 and np.isclose(x[-1], 0.3)


def test_point_deflection_matrix_is_exact_for_a_cubic():
    s = _beam(("free", "free"))
    coef = (2e-3, 1e-2, -0.4, 1.1)
    u = _cubic_dofs(s, *coef)
    for x in (0.0, 0.017, 0.15, 0.2999, 0.3):
        a, b, c, d = coef
        assert point_deflection_matrix(s, x) @ u == pytest.approx(a + b * x + c * x**2 + d * x**3, abs=1e-15)


def test_supported_nodes_read_zero_and_leading_axes_are_kept():
    s = _beam(("clamped", "pinned"))
    u = np.random.default_rng(0).normal(size=(3, 2, s.n_dof))
    w = nodal_deflection(s, u)
    assert w.shape == (3, 2, 7)
    assert np.all(w[..., 0] == 0) and np.all(w[..., -1] == 0)


def test_chain_is_drawn_at_integer_positions():
    s = febeam.chain([2.0, 0.5], [600.0, 3000.0], [4.0, 0.4])
    np.testing.assert_array_equal(node_positions(s), [1.0, 2.0])
    np.testing.assert_array_equal(nodal_deflection(s, np.array([0.1, -0.2])), [0.1, -0.2])


def test_bad_input_names_the_argument():
    s = _beam()
    with pytest.raises(AnalysisError, match="u must have 12 entries"):
        nodal_deflection(s, np.zeros(5))
    with pytest.raises(AnalysisError, match="x must lie on the beam"):
        point_deflection_matrix(s, 0.5)
    with pytest.raises(AnalysisError, match="per_element"):
        smooth_deflection(s, np.zeros(s.n_dof), per_element=0)
