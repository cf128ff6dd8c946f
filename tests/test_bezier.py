"""Cubic Bézier evaluation and the two-curve swing-ankle path."""
from __future__ import annotations

import numpy as np
import pytest

from walkfit.walk._bezier import ankle_path, ankle_path_control_points, cubic_bezier, power_coefficients


def de_casteljau(P, u):
    pts = [np.asarray(p, dtype=float) for p in P]
    while len(pts) > 1:
        pts = [(1 - u) * a + u * b for a, b in zip(pts[:-1], pts[1:])]
    return pts[0]


def test_matches_de_casteljau_and_hits_the_end_points():
    rng = np.random.default_rng(1)
    for _ in range(10):
        P = rng.normal(size=(4, 2))
        u = rng.uniform(0, 1, size=7)
        got = cubic_bezier(P, u)
        want = np.array([de_casteljau(P, x) for x in u])
        np.testing.assert_allclose(got, want, atol=1e-13)
        np.testing.assert_allclose(cubic_bezier(P, 0.0), P[0], atol=1e-15)
        np.testing.assert_allclose(cubic_bezier(P, 1.0), P[3], atol=1e-15)


def test_end_tangents_point_at_the_inner_control_points():
    P = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 2.0], [4.0, 0.0]])
    h = 1e-6
    d0 = (cubic_bezier(P, h) - cubic_bezier(P, 0.0)) / h
    d1 = (cubic_bezier(P, 1.0) - cubic_bezier(P, 1 - h)) / h
    np.testing.assert_allclose(d0, 3 * (P[1] - P[0]), rtol=1e-4)
    np.testing.assert_allclose(d1, 3 * (P[3] - P[2]), rtol=1e-4)


def test_broadcasts_over_leading_dimensions_and_any_dimension():
    rng = np.random.default_rng(2)
    P = rng.normal(size=(5, 3, 4, 3))
    u = np.linspace(0, 1, 6)
    out = cubic_bezier(P, u)
    assert out.shape == (5, 3, 6, 3)
    np.testing.assert_allclose(out[2, 1, 4], de_casteljau(P[2, 1], u[4]), atol=1e-13)


def test_power_coefficients_are_the_same_cubic():
    rng = np.random.default_rng(3)
    P = rng.normal(size=(4, 8))
    c0, c1, c2, c3 = power_coefficients(*P)
    for u in (0.0, 0.3, 0.77, 1.0):
        horner = c0 + u * (c1 + u * (c2 + u * c3))
        np.testing.assert_allclose(horner, cubic_bezier(P.T[:, :, None], u)[:, 0], atol=1e-13)


def test_ankle_path_curves_are_anchored_as_documented():
    lift, peak, land = np.array([0.0, 0.12]), np.array([0.35, 0.2]), np.array([0.7, 0.08])
    lift_cp, p1, p2, land_cp = np.array([0.05, 0.04]), np.array([-0.1, 0.0]), np.array([0.1, 0.01]), \
        np.array([-0.04, 0.03])
    cps = ankle_path_control_points(lift, peak, land, lift_cp, p1, p2, land_cp)
    np.testing.assert_allclose(cps[0], [lift, lift + lift_cp, peak + p1, peak])
    np.testing.assert_allclose(cps[1], [peak, peak + p2, land + land_cp, land])
    path = ankle_path(lift, peak, land, lift_cp, p1, p2, land_cp, n=21)
    assert path.shape == (41, 2)
    np.testing.assert_allclose(path[0], lift)
    np.testing.assert_allclose(path[20], peak)
    np.testing.assert_allclose(path[-1], land)
    # continuous: no jump bigger than the curves' own sampling steps
    assert np.linalg.norm(np.diff(path, axis=0), axis=1).max() < 0.05


def test_bad_shapes_raise():
    with pytest.raises(ValueError, match="control_points"):
        cubic_bezier(np.zeros((3, 2)), 0.5)
    with pytest.raises(ValueError, match="u must be"):
        cubic_bezier(np.zeros((4, 2)), np.zeros((2, 2)))
    with pytest.raises(ValueError, match=r"ankle_path: n = 1 is outside \[2, inf\)"):
        ankle_path([0, 0], [1, 1], [2, 0], [0, 0], [0, 0], [0, 0], [0, 0], n=1)
    with pytest.raises(TypeError, match="ankle_path: n must be an integer"):
        ankle_path([0, 0], [1, 1], [2, 0], [0, 0], [0, 0], [0, 0], [0, 0], n=5.0)
    with pytest.raises(TypeError, match="control_points must be an array of numbers"):
        cubic_bezier([["a", "b"]] * 4, 0.5)
    with pytest.raises(ValueError, match="shape"):
        ankle_path_control_points([0, 0, 0], [1, 1, 1], [2, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0],
                                  [0, 0, 0])
