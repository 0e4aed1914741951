"""Lumped spring-mass-damper chains: matrices, frequencies and validation."""

from __future__ import annotations

import numpy as np
import pytest

from febeam import ModelError, chain, modes, sdof


def test_two_dof_matrices_are_eq_2_28():
    """Table 8: m1 = 2, m2 = 0.5, k1 = 600, k2 = 3000, c1 = 4, c2 = 0.4."""
    s = chain([2, 0.5], [600, 3000], [4, 0.4])
    np.testing.assert_array_equal(s.M, [[2, 0], [0, 0.5]])
    np.testing.assert_array_equal(s.K, [[3600, -3000], [-3000, 3000]])
    np.testing.assert_array_equal(s.C, [[4.4, -0.4], [-0.4, 0.4]])
    assert s.dof_labels == ("x1", "x2")
    np.testing.assert_array_equal(s.base_influence, [1, 1])
    assert not s.is_sparse and s.damping is None  # a general C


def test_two_dof_undamped_frequencies_closed_form():
    """det(K - w^2 M) = 0 is a quadratic in w^2, solved here by hand."""
    m1, m2, k1, k2 = 2.0, 0.5, 600.0, 3000.0
    a = m1 * m2
    b = -(m1 * k2 + m2 * (k1 + k2))
    c = k1 * k2
    lam = np.sort(np.roots([a, b, c]))
    w = modes(chain([m1, m2], [k1, k2])).omega
    np.testing.assert_allclose(w, np.sqrt(lam), rtol=1e-13)
    np.testing.assert_allclose(w, [15.4283, 86.9596], atol=5e-5)  # REFERENCES.md


def test_sdof():
    s = sdof(1.0, 1e4, 10.0)
    assert s.n_dof == 1 and s.M[0, 0] == 1 and s.K[0, 0] == 1e4 and s.C[0, 0] == 10
    assert modes(s).omega[0] == pytest.approx(100.0, rel=1e-14)


def test_long_chain_frequencies_closed_form():
    """n equal masses and springs, grounded at one end and free at the other:
    omega_j = 2 sqrt(k/m) sin((2j - 1) pi / (2 (2n + 1)))."""
    n, m, k = 30, 0.2, 50.0
    w = modes(chain([m] * n, [k] * n)).omega
    j = np.arange(1, n + 1)
    np.testing.assert_allclose(w, 2 * np.sqrt(k / m) * np.sin((2 * j - 1) * np.pi / (2 * (2 * n + 1))), rtol=1e-12)


def test_undamped_chain_has_no_c_and_labels_are_used():
    s = chain([1.0, 1.0], [1.0, 1.0], labels=("top", "bottom"), name="pair")
    assert s.C is None and s.dof_labels == ("top", "bottom") and s.name == "pair"
    assert s.dof("bottom") == 1


@pytest.mark.parametrize(
    "args, pattern",
    [
        (([], []), r"m must hold at least one mass, got an empty list"),
        (([1, -1], [1, 1]), r"m\[1\] must be > 0, got -1"),
        (([1], [0]), r"k\[0\] must be > 0, got 0"),
        (([1, 2], [1]), r"k must have one entry per mass \(2\), got 1"),
        (([1], [1], [-1]), r"c\[0\] must be >= 0, got -1"),
        (([1], [1], [1, 2]), r"c must have one entry per mass \(1\), got 2"),
        ((["a"], [1]), r"m\[0\] must be a real number, got 'a'"),
        (([float("nan")], [1]), r"m\[0\] must be finite, got nan"),
    ],
)
def test_chain_validation(args, pattern):
    with pytest.raises(ModelError, match=pattern):
        chain(*args)
