"""Convergence *rates* of the beam finite elements (fitted slopes, not single values).

Hermite cubics with the consistent mass matrix: frequency error O(h^4);
row-sum lumped mass: O(h^2).  The slope of log(error) against log(h) is
fitted over meshes where the error (>= 1e-9) is far above round-off
(the flexibility eigensolver is accurate to ~1e-15).
"""

from __future__ import annotations

import numpy as np
import pytest

from febeam import Beam, modes

AL = dict(length=0.132, b=20.32e-3, h=2.03e-3, E=68e9, rho=2700.0)

BETA_L = {
    ("clamped", "free"): [1.875104068711961, 4.694091132974174, 7.854757438237613],
    ("pinned", "pinned"): [np.pi, 2 * np.pi, 3 * np.pi],
    ("clamped", "clamped"): [4.730040744862704, 7.853204624095838, 10.995607838001671],
    ("free", "free"): [4.730040744862704, 7.853204624095838, 10.995607838001671],
}

MESHES = np.array([8, 12, 16, 24, 32])


def _errors(pair, mass, meshes=MESHES):
    beam = Beam.rectangular(**AL, supports=pair, mass=mass)
    ref = np.array([beam.analytic_frequency(x) for x in BETA_L[pair]])
    err = []
    for n in meshes:
        res = modes(beam.refined(int(n)).system(), 3 + 2)
        w = res.omega[res.n_rigid : res.n_rigid + 3]
        err.append(np.abs(w / ref - 1))
    return np.array(err)  # (n_meshes, 3)


def _slopes(err, meshes=MESHES):
    h = 1.0 / meshes
    return np.array([np.polyfit(np.log(h), np.log(err[:, k]), 1)[0] for k in range(err.shape[1])])


@pytest.mark.parametrize("pair", list(BETA_L), ids=lambda p: "-".join(p))
def test_consistent_mass_converges_at_fourth_order(pair):
    err = _errors(pair, "consistent")
    assert err.min() > 1e-11  # far above round-off: the fit measures discretisation error
    slopes = _slopes(err)
    assert np.all((slopes >= 3.8) & (slopes <= 4.2)), slopes


@pytest.mark.parametrize("pair", [("clamped", "free"), ("pinned", "pinned")], ids=lambda p: "-".join(p))
def test_lumped_mass_converges_at_second_order(pair):
    err = _errors(pair, "lumped")
    slopes = _slopes(err)
    assert np.all((slopes >= 1.8) & (slopes <= 2.2)), slopes


def test_error_constant_is_mesh_independent():
    """Asymptotic regime: err * n^4 settles (Richardson check between the two finest meshes)."""
    err = _errors(("clamped", "free"), "consistent", np.array([32, 64]))
    c = err * np.array([32, 64])[:, None] ** 4
    np.testing.assert_allclose(c[1], c[0], rtol=0.02)
