"""Input validation of the problem and discretisation dataclasses."""

from __future__ import annotations

import math

import pytest

import ngcrack as nc

pytestmark = pytest.mark.unit


@pytest.mark.parametrize("kwargs, name", [
    (dict(peclet=0.0), "peclet"), (dict(peclet=-1.0), "peclet"), (dict(peclet=math.inf), "peclet"),
    (dict(peclet=math.nan), "peclet"), (dict(peclet=1.0, poisson_ratio=0.5), "poisson_ratio"),
    (dict(peclet=1.0, applied_strain=0.0), "applied_strain"),
    (dict(peclet=1.0, condition="plane"), "condition"), (dict(peclet=1.0, faces="wet"), "faces"),
])
def test_problem_rejects(kwargs, name):
    with pytest.raises(ValueError, match=name):
        nc.StripProblem(**kwargs)


def test_problem_type_errors():
    with pytest.raises(TypeError, match="peclet"):
        nc.StripProblem(peclet="10")


@pytest.mark.parametrize("kwargs, name", [
    (dict(order=0), "order"), (dict(order=11), "order"), (dict(maxh=0.0), "maxh"),
    (dict(length=1.0), "length"), (dict(jintegral_radii=(0.5,)), "jintegral_radii"),
    (dict(jintegral_radii=(0.5, 1.2)), "jintegral_radii"), (dict(inverse="sparsecholesky"), "inverse"),
])
def test_discretization_rejects(kwargs, name):
    with pytest.raises(ValueError, match=name):
        nc.Discretization(**kwargs)


def test_order_must_be_integer():
    with pytest.raises(TypeError, match="order"):
        nc.Discretization(order=2.5)


def test_problem_is_frozen_and_hashable():
    p = nc.StripProblem(peclet=1)
    with pytest.raises(AttributeError):
        p.peclet = 2.0
    assert p == nc.StripProblem(peclet=1.0) and hash(p) == hash(nc.StripProblem(peclet=1.0))


def test_tip_levels_follow_the_diffusion_length():
    d = nc.Discretization()
    assert d.resolved_tip_levels(1e-6) > d.resolved_tip_levels(1.0)
    smallest = d.tip_size * d.tip_factor ** d.resolved_tip_levels(1e-6)
    assert smallest <= d.tip_depth * 1e-6
