"""Polytopes, multilinear weights and gain interpolation."""

from __future__ import annotations

import numpy as np
import pytest

from sumo_lpv.lpv.gain_schedule import GainSchedule
from sumo_lpv.lpv.paper_gains import DYNAMIC_TABLE, KINEMATIC_TABLE, vertex_gains
from sumo_lpv.lpv.polytope import BoxPolytope

BOX = BoxPolytope(("v_d", "omega", "theta_e"), (1.0, -1.417, -0.139), (18.0, 1.417, 0.139))


def test_vertices_are_in_product_order():
    V = BOX.vertices()
    assert V.shape == (8, 3)
    assert V[0].tolist() == [1.0, -1.417, -0.139]
    assert V[1].tolist() == [1.0, -1.417, 0.139]
    assert V[4].tolist() == [18.0, -1.417, -0.139]
    assert len({tuple(v) for v in V}) == 8


def test_weights_are_a_partition_of_unity_and_reproduce_affine_functions():
    rng = np.random.default_rng(0)
    V = BOX.vertices()
    for point in rng.uniform(BOX.lower, BOX.upper, size=(200, 3)):
        w = BOX.weights(point)
        assert (w >= 0).all()
        assert w.sum() == pytest.approx(1.0, abs=1e-12)
        assert w @ V == pytest.approx(point, abs=1e-12)


def test_weights_are_one_hot_at_vertices():
    for i, vertex in enumerate(BOX.vertices()):
        assert np.array_equal(BOX.weights(vertex), np.eye(8)[i])


def test_clamping_is_counted():
    schedule = GainSchedule(BOX, np.arange(8 * 6, dtype=float).reshape(8, 2, 3))
    inside = schedule.gain((5.0, 0.0, 0.0))
    assert schedule.clamped_count == 0
    outside = schedule.gain((30.0, 5.0, 0.0))
    assert schedule.clamped_count == 1
    assert np.array_equal(outside, schedule.gain((18.0, 1.417, 0.0)))
    assert not np.array_equal(inside, outside)
    q, moved = BOX.clamp([0.0, 0.0, 0.0])
    assert moved and q[0] == 1.0


def test_bounds_must_be_ordered():
    with pytest.raises(ValueError, match="upper"):
        BoxPolytope(("v",), (2.0,), (1.0,))


@pytest.mark.parametrize("which", ["kinematic", "dynamic"])
def test_interpolated_gain_at_each_vertex_is_that_vertex_gain(which, shipped_design):
    loop = getattr(shipped_design, which)
    schedule = loop.schedule()
    for vertex, K in zip(loop.polytope.vertices(), loop.gains, strict=True):
        assert np.array_equal(schedule.gain(tuple(vertex)), K)
        assert schedule.flat_gain(tuple(vertex)) == pytest.approx(K.ravel().tolist(), abs=0)


@pytest.mark.parametrize("table, box", [
    (KINEMATIC_TABLE, BOX),
    (DYNAMIC_TABLE, BoxPolytope(("v", "sigma"), (1.0, 0.0873), (18.0, 0.9599))),
])
def test_paper_tables_are_placed_by_their_coordinates(table, box):
    gains = vertex_gains(table, box)
    schedule = GainSchedule(box, gains)
    for corner, K in table.values():
        assert np.allclose(schedule.gain(corner), K, rtol=0, atol=1e-12)
