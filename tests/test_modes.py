"""Undamped modes: orthonormality, solver agreement, effective masses, accuracy at any mesh size."""

from __future__ import annotations

import numpy as np
import pytest

from febeam import AnalysisError, Beam, ModalResult, chain, modes

AL = dict(length=0.132, b=20.32e-3, h=2.03e-3, E=68e9, rho=2700.0)
CANTILEVER = [1.875104068711961, 4.694091132974174, 7.854757438237613, 10.995540734875465]


def _m_orthonormality_error(system, res):
    G = res.shapes.T @ (system.M @ res.shapes)
    return np.abs(G - np.eye(res.n_modes)).max()


@pytest.mark.parametrize("method", ["dense", "shift-invert", "flexibility"])
@pytest.mark.parametrize("supports", [("clamped", "free"), ("free", "free"), ("pinned", "free")])
def test_modes_are_mass_orthonormal_and_solve_the_eigenproblem(method, supports):
    s = Beam.rectangular(**AL, n_elements=30, supports=supports).system()
    res = modes(s, 8, method=method)
    assert res.method == method
    assert _m_orthonormality_error(s, res) < 1e-10
    K, M = s.dense("K"), s.dense("M")
    for j in range(res.n_rigid, res.n_modes):
        phi = res.shapes[:, j]
        r = K @ phi - res.omega[j] ** 2 * (M @ phi)
        assert np.linalg.norm(r) <= 1e-7 * res.omega[j] ** 2 * np.linalg.norm(M @ phi)
    # rigid modes are in the null space of K
    for j in range(res.n_rigid):
        assert np.linalg.norm(K @ res.shapes[:, j]) <= 1e-6 * np.abs(K).max() * np.abs(res.shapes[:, j]).max()


def test_solvers_agree_on_a_moderate_mesh():
    """Free-free, 60 elements: every solver finds the 2 rigid modes and the same elastic ones.
    LAPACK's dense solve is accurate to ~eps * lambda_max / lambda_1 ~ 1e-8 here."""
    s = Beam.rectangular(**AL, n_elements=60, supports=("free", "free")).system()
    ref = modes(s, 8, method="flexibility")
    assert ref.n_rigid == 2
    for method, rtol in (("shift-invert", 1e-10), ("dense", 2e-8)):
        res = modes(s, 8, method=method)
        assert res.n_rigid == 2
        np.testing.assert_array_equal(res.omega[:2], 0.0)
        np.testing.assert_allclose(res.omega[2:], ref.omega[2:], rtol=rtol)
        # same shapes up to round-off (the sign convention makes them identical)
        np.testing.assert_allclose(res.shapes[:, 2:], ref.shapes[:, 2:], atol=1e-6 * np.abs(ref.shapes).max())


def test_rigid_modes_are_counted_however_few_modes_are_asked_for():
    s = Beam.rectangular(**AL, n_elements=60, supports=("free", "free")).system()
    for method in ("dense", "shift-invert", "flexibility"):
        assert modes(s, 1, method=method).n_rigid == 1
        assert modes(s, 3, method=method).n_rigid == 2
    # a chain has no rigid mode; a long soft chain's low modes are not mistaken for one
    c = chain([1.0] * 200, [1.0] * 200)
    assert modes(c, 3, method="dense").n_rigid == 0


def test_auto_method_choice():
    beam = Beam.rectangular(**AL, n_elements=40)
    assert modes(beam.system(), 5).method == "flexibility"
    assert modes(chain([1, 2], [3, 4])).method == "dense"
    assert modes(beam.refined(3).system()).method == "dense"  # every mode asked for


def test_effective_masses_sum_to_the_translational_mass_over_all_modes():
    for s in (
        Beam.rectangular(**AL, n_elements=20).system(),
        Beam.rectangular(**AL, n_elements=15, supports=("pinned", "pinned")).system(),
        Beam.rectangular(**AL, n_elements=15, supports=("free", "free")).system(),
        chain([2, 0.5, 1.0], [600, 3000, 100]),
    ):
        res = modes(s, s.n_dof)
        assert res.effective_mass.sum() == pytest.approx(s.translational_mass, rel=1e-11)
        assert res.total_mass == pytest.approx(s.translational_mass)
        np.testing.assert_allclose(res.effective_mass, res.participation**2)


def test_cantilever_effective_mass_fractions_converge_to_the_continuous_values():
    """Continuous cantilever: m_eff,n / (rho A L) = (2 sigma_n / beta_n L)^2,
    sigma_n = (cosh + cos) / (sinh + sin) at beta_n L (0.6131, 0.1883, 0.0647)."""
    lam = np.array(CANTILEVER[:3])
    sigma = (np.cosh(lam) + np.cos(lam)) / (np.sinh(lam) + np.sin(lam))
    exact = (2 * sigma / lam) ** 2
    np.testing.assert_allclose(exact, [0.6131, 0.1883, 0.0647], atol=1e-4)
    beam = Beam.rectangular(**AL)
    errs = []
    for n in (20, 40, 80):
        res = modes(beam.refined(n).system(), 3)
        errs.append(np.abs(res.effective_mass / beam.beam_mass / exact - 1))
    errs = np.array(errs)
    assert errs[-1].max() < 1e-4
    assert np.all(errs[1:] < errs[:-1] / 6)  # at least O(h^2.5); observed O(h^3)


def test_free_free_rigid_translation_carries_all_the_effective_mass():
    s = Beam.rectangular(**AL, n_elements=20, supports=("free", "free")).system()
    res = modes(s, 6)
    assert res.n_rigid == 2
    np.testing.assert_array_equal(res.omega[:2], 0.0)
    assert res.effective_mass[:2].sum() == pytest.approx(s.translational_mass, rel=1e-12)
    # symmetric and antisymmetric elastic modes have ~zero participation (orthogonal to the translation)
    assert np.abs(res.effective_mass[2:]).max() < 1e-12 * s.translational_mass


@pytest.mark.parametrize("n_el", [1000, 10_000])
def test_default_solver_is_accurate_on_fine_meshes(n_el):
    """Issue 2, item 11: within 1e-8 of the analytic values (discretisation error < 1e-12 here)."""
    beam = Beam.rectangular(**AL, n_elements=n_el)
    res = modes(beam.system(), 4)
    exact = np.array([beam.analytic_frequency(x) for x in CANTILEVER])
    disc = 3.4e-9 * (40 / n_el) ** 4 * (np.arange(1, 5) ** 4 * 1.1)  # h^4 law from the 40-element error
    assert np.all(np.abs(res.omega / exact - 1) <= np.maximum(1e-8, disc))


#: beta_n L of the first three elastic modes (classical frequency equations; free-free = clamped-clamped)
BETA_L_ENDS = {
    ("clamped", "free"): CANTILEVER[:3],
    ("pinned", "pinned"): [np.pi, 2 * np.pi, 3 * np.pi],
    ("clamped", "clamped"): [4.730040744862704, 7.853204624095838, 10.995607838001671],
    ("free", "free"): [4.730040744862704, 7.853204624095838, 10.995607838001671],
}


@pytest.mark.parametrize("pair", list(BETA_L_ENDS), ids=lambda p: "-".join(p))
def test_flexibility_lanczos_reaches_round_off_at_ten_thousand_elements(pair):
    """At 10^4 elements the h^4 discretisation error is ~1e-18: the analytic values are the reference.

    Measured: 2e-15 (cantilever, free-free), 4e-14 (pinned-pinned), 2e-13 (clamped-clamped), the same as
    before the Lanczos iteration moved to ARPACK's shift-invert mode (old and new agree to 1e-12 at most).
    """
    beam = Beam.rectangular(**AL, n_elements=10_000, supports=pair)
    s = beam.system()
    res = modes(s, 5)
    assert res.method == "flexibility"
    w = res.omega[res.n_rigid : res.n_rigid + 3]
    exact = np.array([beam.analytic_frequency(x) for x in BETA_L_ENDS[pair]])
    assert np.abs(w / exact - 1).max() < 1e-12
    assert _m_orthonormality_error(s, res) < 1e-10

def test_sign_convention_largest_translation_positive():
    s = Beam.rectangular(**AL, n_elements=20).system()
    res = modes(s, 4)
    w = res.shapes[s.base_influence == 1]
    idx = np.argmax(np.abs(w), axis=0)
    assert np.all(w[idx, np.arange(4)] > 0)


def test_result_is_frozen_and_readable():
    res = modes(chain([2, 0.5], [600, 3000]))
    assert isinstance(res, ModalResult)
    with pytest.raises(AttributeError):
        res.omega = np.zeros(2)  # type: ignore[misc]
    assert "2 modes" in repr(res) and "rad/s" in repr(res) and "dense" in repr(res)
    np.testing.assert_allclose(res.frequency_hz, res.omega / (2 * np.pi))
    np.testing.assert_allclose(res.effective_mass_fraction.sum(), 1.0)
    assert res.shapes.shape == (2, 2)


@pytest.mark.parametrize(
    "kw, pattern",
    [
        (dict(n=0), r"n must be an integer >= 1, got 0"),
        (dict(n=2.5), r"n must be an integer >= 1, got 2.5"),
        (dict(n=999), r"n must be at most the number of DOFs \(80\), got 999"),
        (dict(n=5, method="lanczos"), r"method must be one of 'auto', 'dense', 'shift-invert', 'flexibility', got 'lanczos'"),
        (dict(n=79, method="shift-invert"), r"n must be below n_dof - 1 = 79 for method='shift-invert', got 79"),
        (dict(n=78, method="flexibility"), r"n must be below n_dof - 2 = 78"),
    ],
)
def test_validation(kw, pattern):
    s = Beam.rectangular(**AL, n_elements=40).system()
    with pytest.raises(AnalysisError, match=pattern):
        modes(s, **kw)


def test_flexibility_needs_a_beam():
    s = chain([1.0] * 20, [1.0] * 20)
    with pytest.raises(AnalysisError, match=r"method='flexibility' needs a beam system"):
        modes(s, 3, method="flexibility")


@pytest.mark.slow
def test_eigen_accuracy_benchmark_quick_runs_and_meets_its_target(tmp_path):
    """validation/benchmarks/eigen_accuracy.py --quick: every mesh within max(1e-8, discretisation error)."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from validation.benchmarks import eigen_accuracy

    assert eigen_accuracy.main(["--quick", "--limit", "0", "--out", str(tmp_path)]) == 0
    text = (tmp_path / "eigen_accuracy.md").read_text()
    assert "All meshes within the target: **yes**" in text
    assert (tmp_path / "eigen_accuracy.png").stat().st_size > 1000


def test_results_are_read_only():
    from febeam import chain, modes, poles

    s = chain([2.0, 0.5], [600.0, 3000.0], [4.0, 0.4])
    for arr in (modes(s).omega, modes(s).shapes, poles(s).omega_i, poles(s).shapes):
        with pytest.raises(ValueError):
            arr[0] = 0.0


def test_modes_of_one_system_are_solved_once_per_request(monkeypatch):
    """An immutable system's modes are computed once per (n, method, sigma) and shared, never recomputed."""
    import importlib

    modes_mod = importlib.import_module("febeam.modal.modes")
    calls = []
    real = modes_mod._dense

    def counted(system, n):
        calls.append(n)
        return real(system, n)

    monkeypatch.setattr(modes_mod, "_dense", counted)
    s = chain([1.0, 2.0, 3.0], [100.0, 200.0, 300.0])
    a = modes(s, 3)
    assert modes(s, 3) is a and calls == [3]
    b = modes(s, 2)  # another request: solved, and its frequencies are the first two of the full solve
    assert calls == [3, 2]
    np.testing.assert_allclose(b.omega, a.omega[:2], rtol=1e-12)
    s2 = s.replace(K=2 * s.K)  # a new system: its own solve, with the doubled stiffness's frequencies
    np.testing.assert_allclose(modes(s2, 3).omega, np.sqrt(2) * a.omega, rtol=1e-12)
    assert calls == [3, 2, 3]
