"""Obstacle coupling terms: zero far away, bounded, no positive work; rollouts around spheres."""

import numpy as np
import pytest
from hypothesis import Phase, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from drake_dmp.demonstrations.thesis import thesis_demo
from drake_dmp.dmp import coupling as cp
from drake_dmp.dmp.learn import fit
from drake_dmp.errors import ParameterError

vec = arrays(float, 3, elements=st.floats(-2, 2))
unit = vec.filter(lambda a: np.linalg.norm(a) > 1e-3).map(lambda a: a / np.linalg.norm(a))
FAST = settings(max_examples=40, deadline=None)
ROLLOUTS = settings(max_examples=25, deadline=None, phases=(Phase.explicit, Phase.reuse, Phase.generate))

#: The bounds under which a rollout whose straight path crosses a sphere must avoid it and
#: still reach its goal: start-goal distance L in [0.2, 2] m anywhere in a 2-m cube, radius in
#: [2 %, 15 %] of L, centre on the segment at [25 %, 75 %] of L, up to half a radius off it.
BOUNDS = {"length": (0.2, 2.0), "radius": (0.02, 0.15), "along": (0.25, 0.75), "offset": 0.5}
_LINE = fit(thesis_demo("linear"), n_basis=50)  # a straight demonstration: straight rollouts


def _terms(position, velocity, centers, radii):
    """Each term of ``coupling.COUPLINGS`` at one state, spheres as their points / ellipsoids."""
    return {term: cp.SphereCoupling(centers, radii, term).acceleration(position, velocity) for term in cp.COUPLINGS}


@FAST
@given(vec, vec, st.floats(0.01, 0.5), unit, st.floats(1.05, 1e3))
def test_the_distance_term_is_zero_beyond_its_influence_at_rest_and_moving_away(p, v, radius, direction, far):
    centers = (p - direction * radius * (1.0 + far))[None]
    assert not cp.SphereCoupling(centers, np.array([radius]), "distance").acceleration(p, v).any()
    d, n = cp.sphere_distances(p, centers, np.array([radius]))
    assert not cp.signed_distance_coupling(d, n, np.zeros(3), influence=10.0).any()
    away = n[0] * (0.1 + abs(float(v @ n[0])))
    assert not cp.signed_distance_coupling(d, n, away, influence=10.0).any()


@FAST
@given(vec, vec, st.floats(0.01, 0.2), unit)
def test_every_term_is_negligible_far_from_every_obstacle(p, v, radius, direction):
    """A sphere 100 radii away: at most 1e-3 of the term's acceleration next to it."""
    centers = (p + direction * 100 * radius)[None]
    near = (p + direction * 1.5 * radius)[None]
    head = -direction * max(float(np.linalg.norm(v)), 0.1)
    radii = np.array([radius])
    far_terms, near_terms = _terms(p, head, centers, radii), _terms(p, head, near, radii)
    gains = {"decay": radius}
    far_terms["steering"] = cp.steering_coupling(p, head + 0.1 * np.cross(head, [0.3, 0.5, 0.8]), centers, **gains)
    near_terms["steering"] = cp.steering_coupling(p, head + 0.1 * np.cross(head, [0.3, 0.5, 0.8]), near, **gains)
    for term, c in far_terms.items():
        assert np.linalg.norm(c) <= 1e-3 * max(np.linalg.norm(near_terms[term]), 1e-6), term


@FAST
@given(arrays(float, (4, 3), elements=st.floats(-1, 1)), st.lists(st.floats(0.001, 0.3), min_size=4, max_size=4),
       vec, arrays(float, 3, elements=st.floats(-20, 20)))
def test_every_term_is_bounded_and_the_distance_term_does_no_positive_work(centers, radii, p, v):
    radii = np.array(radii)
    for term, c in _terms(p, v, centers, radii).items():
        assert np.all(np.isfinite(c)) and np.linalg.norm(c) <= 500.0 * (1 + 1e-12), term
    d, n = cp.sphere_distances(p, centers, radii)
    c = cp.signed_distance_coupling(d, n, v, max_acceleration=50.0, influence=0.2)
    assert np.linalg.norm(c) <= 50.0 * (1 + 1e-12)
    assert c @ v <= 1e-12 * (1 + np.linalg.norm(c) * np.linalg.norm(v))
    assert not cp.signed_distance_coupling(d, n, np.zeros(3)).any()


def test_head_on_approach_is_turned_aside():
    """Straight at a sphere's centre the steering part still picks a side (no stall)."""
    d, n = cp.sphere_distances([0.0, 0.0, 0.3], np.zeros((1, 3)), np.array([0.2]))
    c = cp.signed_distance_coupling(d, n, [0.0, 0.0, -1.0], influence=0.2)
    assert c[2] > 0 and np.linalg.norm(c[:2]) > 0


def _crossing(start, direction, length, radius, along, side, offset):
    """Goal and sphere of a movement within :data:`BOUNDS` (fractions in [0, 1] of each range)."""
    lo, hi = BOUNDS["length"]
    length = lo + length * (hi - lo)
    goal = start + length * direction
    lo, hi = BOUNDS["radius"]
    radius = length * (lo + radius * (hi - lo))
    lo, hi = BOUNDS["along"]
    side = np.cross(direction, side)
    side /= max(np.linalg.norm(side), 1e-12)
    center = start + (lo + along * (hi - lo)) * length * direction + side * offset * BOUNDS["offset"] * radius
    return goal, center, radius, length


fraction = st.floats(0.0, 1.0)


@ROLLOUTS
@given(arrays(float, 3, elements=st.floats(-1, 1)), unit, fraction, fraction, fraction, unit, fraction)
def test_a_rollout_whose_straight_path_crosses_a_sphere_never_enters_it_and_reaches_the_goal(
        start, direction, length, radius, along, side, offset):
    goal, center, radius, length = _crossing(start, direction, length, radius, along, side, offset)
    free = _LINE.rollout(start=start, goal=goal)
    assert (np.linalg.norm(free.positions - center, axis=1) - radius).min() < 0  # the straight path crosses
    traj = _LINE.rollout(start=start, goal=goal, obstacles=[(*center, radius)])
    clearance = np.linalg.norm(traj.positions - center, axis=1) - radius
    assert clearance.min() > 0.0
    assert np.linalg.norm(traj.positions[-1] - goal) <= 0.02 * length + np.linalg.norm(free.positions[-1] - goal)
    assert np.linalg.norm(traj.velocities[-1] - free.velocities[-1]) <= 0.1 * length / _LINE.duration


def test_rollout_refuses_bad_obstacles_and_keeps_the_plain_path():
    with pytest.raises(ParameterError, match="coupling"):
        _LINE.rollout(obstacles=[(0, 0, 0, 0.1)], coupling="magnet")
    with pytest.raises(ParameterError, match="radius"):
        _LINE.rollout(obstacles=[(0, 0, 0, -0.1)])
    with pytest.raises(ParameterError, match="coupling"):
        _LINE.rollout(coupling="park")
    with pytest.raises(ParameterError, match="coupling_gains"):
        _LINE.rollout(options=cp_options(coupling_gains={"nonsense": 1.0}))
    plain = _LINE.rollout()
    assert np.array_equal(_LINE.rollout(obstacles=[]).positions, plain.positions)
    far = _LINE.rollout(obstacles=[(50.0, 50.0, 50.0, 0.1)])  # never within reach: the same motion,
    assert np.allclose(far.positions, plain.positions, rtol=0, atol=1e-6)  # on a finer step


def cp_options(**fields):
    from drake_dmp.dmp.rollout import RolloutOptions

    return RolloutOptions(obstacles=((0.6, 0.6, 0.6, 0.1),), **fields)
