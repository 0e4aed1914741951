"""LinearSystem: immutability, derived systems, validation."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from febeam import Beam, LinearSystem, ModelError, RayleighDamping, chain


def _two_dof():
    return chain([2, 0.5], [600, 3000], [4, 0.4])


def test_matrices_are_read_only_and_fields_frozen():
    s = _two_dof()
    with pytest.raises(ValueError):
        s.M[0, 0] = 5.0
    with pytest.raises(AttributeError):
        s.K = np.eye(2)  # type: ignore[misc]
    with pytest.raises(ValueError):
        s.base_influence[0] = 2.0


def test_input_arrays_are_copied():
    M = np.eye(2)
    s = LinearSystem(M=M, K=np.eye(2))
    M[0, 0] = 9.0
    assert s.M[0, 0] == 1.0


def test_with_rayleigh_returns_a_new_system():
    s = _two_dof().without_damping()
    d = s.with_rayleigh(0.3, 2e-3)
    assert s.C is None and s.damping is None
    np.testing.assert_allclose(d.C, 0.3 * s.M + 2e-3 * s.K)
    assert d.damping == RayleighDamping(0.3, 2e-3)
    np.testing.assert_allclose(d.damping.zeta(np.array([10.0])), 0.3 / 20 + 2e-3 * 10 / 2)
    assert d.without_damping().C is None


def test_with_damping_marks_a_general_c():
    s = _two_dof().with_rayleigh(0.1, 0.0)
    g = s.with_damping(np.diag([1.0, 0.0]))
    assert g.damping is None and g.is_damped


def test_sparse_systems_stay_sparse():
    s = Beam.rectangular(0.1, 0.01, 0.001, 70e9, 2700, n_elements=10).system()
    assert s.is_sparse
    d = s.with_rayleigh(1.0, 1e-6)
    assert sp.issparse(d.C)
    np.testing.assert_allclose(d.dense("C"), 1.0 * s.dense("M") + 1e-6 * s.dense("K"))
    assert sp.issparse(s.damping_matrix()) and s.damping_matrix().nnz == 0


def test_dense_and_damping_matrix_of_undamped_system():
    s = _two_dof().without_damping()
    np.testing.assert_array_equal(s.dense("C"), np.zeros((2, 2)))
    np.testing.assert_array_equal(s.damping_matrix(), np.zeros((2, 2)))
    assert not s.is_damped


def test_translational_mass_and_dof_lookup():
    s = _two_dof()
    assert s.translational_mass == pytest.approx(2.5)
    assert s.dof("x2") == 1
    with pytest.raises(ModelError, match=r"dof 'x9' is not a DOF of 'chain'; DOFs are x1, x2"):
        s.dof("x9")


def test_repr_is_readable():
    r = repr(Beam.rectangular(0.1, 0.01, 0.001, 70e9, 2700, n_elements=10).system())
    assert "n_dof=20" in r and "sparse" in r and "10 beam elements" in r and "undamped" in r
    assert "general C" in repr(_two_dof())


@pytest.mark.parametrize(
    "kw, pattern",
    [
        (dict(M=np.ones((2, 3)), K=np.eye(2)), r"M must be a square matrix, got shape \(2, 3\)"),
        (dict(M=np.eye(2), K=np.eye(3)), r"K must have the shape of M \(2, 2\), got \(3, 3\)"),
        (dict(M=np.array([[1, 1], [0, 1.0]]), K=np.eye(2)), r"M must be symmetric"),
        (dict(M=np.eye(2), K=np.array([[1, 2], [0, 1.0]])), r"K must be symmetric"),
        (dict(M=np.eye(2), K=np.array([[1, np.nan], [np.nan, 1]])), r"K contains non-finite entries"),
        (dict(M=np.eye(2), K=np.eye(2), C=np.eye(3)), r"C must have the shape of M \(2, 2\), got \(3, 3\)"),
        (dict(M=np.eye(2), K=np.eye(2), dof_labels=("a",)), r"dof_labels must have 2 entries, got 1"),
        (dict(M=np.eye(2), K=np.eye(2), dof_labels=("a", "a")), r"dof_labels must be unique"),
        (dict(M=np.eye(2), K=np.eye(2), base_influence=[1, 2, 3]), r"base_influence must have shape \(2,\), got \(3,\)"),
    ],
)
def test_validation(kw, pattern):
    with pytest.raises(ModelError, match=pattern):
        LinearSystem(**kw)


@pytest.mark.parametrize("alpha, beta", [(np.nan, 0.0), (0.0, np.inf), ("1", 0.0)])
def test_with_rayleigh_rejects_non_finite_coefficients(alpha, beta):
    with pytest.raises(ModelError, match=r"(alpha|beta) must be"):
        _two_dof().with_rayleigh(alpha, beta)


def test_mass_without_inertia_on_a_dof_is_rejected():
    import numpy as np

    from febeam import LinearSystem, ModelError

    with pytest.raises(ModelError, match=r"M must be positive definite; its diagonal entry 1 is 0\.0"):
        LinearSystem(M=np.diag([1.0, 0.0]), K=np.eye(2))


def test_replacing_a_matrix_drops_a_stale_damping_law():
    """A Rayleigh tag must never outlive the C it describes (else poles() would trust the tag)."""
    import numpy as np

    from febeam import chain, poles

    s = chain([2.0, 0.5], [600.0, 3000.0]).with_rayleigh(0.1, 1e-3)
    C2 = s.dense("C")
    C2[1, 1] += 0.4  # a dashpot on mass 2: no longer proportional
    t = s.replace(C=C2)
    assert t.damping is None
    np.testing.assert_allclose(poles(t).omega_i, poles(t, method="state-space").omega_i, rtol=1e-12)
    stiffer = s.replace(K=2 * s.dense("K"))
    assert stiffer.damping is None  # C = 0.1 M + 1e-3 K_old is not 0.1 M + 1e-3 K_new


def test_a_rayleigh_tag_that_does_not_match_c_is_rejected():
    import numpy as np

    from febeam import LinearSystem, ModelError, RayleighDamping

    M, K = np.eye(2), np.array([[2.0, -1.0], [-1.0, 1.0]])
    with pytest.raises(ModelError, match="C does not equal alpha M \\+ beta K"):
        LinearSystem(M=M, K=K, C=0.5 * M, damping=RayleighDamping(0.1, 0.0))
