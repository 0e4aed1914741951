"""Every validation rule of the beam builder gives a clear error naming the field and the value."""

from __future__ import annotations

import math

import pytest

from febeam import Beam, ModelError, PointMass

AL = dict(length=0.132, b=20.32e-3, h=2.03e-3, E=68e9, rho=2700.0)


@pytest.mark.parametrize(
    "field, value, allowed",
    [
        ("length", 0.0, "> 0"),
        ("length", -0.1, "> 0"),
        ("length", math.inf, "finite"),
        ("b", -1.0, "> 0"),
        ("h", math.nan, "finite"),
        ("E", 0.0, "> 0"),
        ("rho", -2700.0, "> 0"),
        ("E", "68e9", "real number"),
    ],
)
def test_non_positive_or_non_numeric_dimensions(field, value, allowed):
    kw = dict(AL)
    kw[field] = value
    with pytest.raises(ModelError) as exc:
        Beam.rectangular(**kw)
    msg = str(exc.value)
    assert msg.startswith(field) and allowed in msg and repr(value) in msg


@pytest.mark.parametrize("field", ["A", "I"])
def test_general_section_checks(field):
    kw = dict(length=1.0, E=1.0, rho=1.0, A=1.0, I=1.0)
    kw[field] = 0.0
    with pytest.raises(ModelError, match=rf"^{field} must be > 0, got 0.0"):
        Beam(**kw)


@pytest.mark.parametrize(
    "supports, pattern",
    [
        (("welded", "free"), r"supports \(left\) must be one of 'clamped', 'pinned', 'sliding', 'free', got 'welded'"),
        (("free", "Clamped"), r"supports \(right\) must be one of .* got 'Clamped'"),
        (("clamped",), r"supports must name two supports \(left, right\), got \('clamped',\)"),
        ("clamped", r"supports must name two supports"),
        (("clamped", "free", "free"), r"supports must name two supports"),
    ],
)
def test_bad_supports(supports, pattern):
    with pytest.raises(ModelError, match=pattern):
        Beam.rectangular(**AL, supports=supports)


@pytest.mark.parametrize("n", [0, -3, 2.5, True, "40"])
def test_bad_element_count(n):
    with pytest.raises(ModelError, match=r"n_elements must be an integer >= 1, got"):
        Beam.rectangular(**AL, n_elements=n)


def test_bad_mass_kind():
    with pytest.raises(ModelError, match=r"mass must be one of 'consistent', 'lumped', got 'diagonal'"):
        Beam.rectangular(**AL, mass="diagonal")


def test_point_mass_off_node():
    # Rejected when the beam is built (and when a refinement moves the nodes away from it).
    with pytest.raises(ModelError, match=r"point mass at x=0.01 m does not lie on a node; nodes are spaced"):
        Beam.rectangular(**AL, n_elements=40, point_masses=(PointMass(0.01, 1e-3),))
    on_node = Beam.rectangular(**AL, n_elements=66, point_masses=(PointMass(0.01, 1e-3),))
    with pytest.raises(ModelError, match="does not lie on a node"):
        on_node.refined(40)
    # on a mesh that has a node there it is accepted
    Beam.rectangular(**AL, n_elements=66, point_masses=(PointMass(0.01, 1e-3),)).system()


def test_point_mass_beyond_the_beam():
    with pytest.raises(ModelError, match=r"point mass x must lie in \[0, length=0.132\], got 0.2"):
        Beam.rectangular(**AL, point_masses=(PointMass(0.2, 1e-3),))


def test_point_masses_must_be_point_mass_objects():
    with pytest.raises(ModelError, match=r"point_masses must hold PointMass objects, got \(0.1, 0.001\)"):
        Beam.rectangular(**AL, point_masses=((0.1, 1e-3),))


@pytest.mark.parametrize(
    "kw, pattern",
    [
        (dict(x=-1.0, mass=1.0), r"point mass x must be >= 0, got -1.0"),
        (dict(x=0.0, mass=0.0), r"point mass mass must be > 0, got 0.0"),
        (dict(x=0.0, mass=-1.0), r"point mass mass must be > 0, got -1.0"),
        (dict(x=0.0, mass=1.0, rotary_inertia=-1e-6), r"point mass rotary_inertia must be >= 0, got -1e-06"),
        (dict(x=0.0, mass=math.nan), r"point mass mass must be finite, got nan"),
    ],
)
def test_point_mass_rules(kw, pattern):
    with pytest.raises(ModelError, match=pattern):
        PointMass(**kw)


def test_errors_are_value_errors():
    with pytest.raises(ValueError):
        Beam.rectangular(**{**AL, "length": -1.0})

