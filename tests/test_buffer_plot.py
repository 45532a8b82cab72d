"""Pictures of buffer checks (viewer/buffer_plot.py) and the reference view that shows them."""

from __future__ import annotations

import numpy as np

from viewer import buffer_plot as bp
from viewer.checks import MaxDistance


def test_clip_positions_are_drawn_after_the_divide_by_w():
    clip = np.array([[1.0, 0.0, 0.0, 2.0], [-2.0, -2.0, 0.0, 2.0], [0.0, 1.0, 0.5, 1.0]])
    assert np.allclose(bp.positions(clip), [[0.5, 0.0], [-1.0, -1.0], [0.0, 1.0]])
    behind = clip.copy()
    behind[0, 3] = -1.0  # not all w > 0: no divide
    assert np.allclose(bp.positions(behind), clip[:, :2])
    assert bp.is_point_buffer(clip) and not bp.is_point_buffer(np.zeros((4, 4), np.int32))
    assert not bp.is_point_buffer(np.zeros((8, 8, 3))) and not bp.is_point_buffer(np.zeros((1, 2)))


def test_a_gpu_point_off_its_ring_shows_apart():
    cpu = np.array([[0.0, 0.0], [1.0, 1.0], [1.0, 0.0]])
    same = bp.points_plot(cpu, cpu)
    off = cpu.copy()
    off[2] = [0.5, 0.6]
    moved = bp.points_plot(cpu, off)
    gpu_at = lambda img: np.argwhere(np.all(img == bp.GPU, axis=-1))  # noqa: E731
    cpu_at = lambda img: np.argwhere(np.all(img == bp.CPU, axis=-1))  # noqa: E731
    assert len(gpu_at(same)) and len(cpu_at(same)), "both rings and dots are drawn"
    lone = gpu_at(moved)
    # the moved dot is far from every CPU ring pixel
    far = [np.min(np.hypot(*(cpu_at(moved) - p).T)) for p in lone]
    assert max(far) > 20 and max(np.min(np.hypot(*(cpu_at(same) - p).T)) for p in gpu_at(same)) < 6


def test_error_bars_stay_under_the_tolerance_line_when_passing():
    err = np.array([0.0, 0.2, 0.5, 1.0])
    img = bp.error_bars(err, 1.0, (40, 50))
    line = 50 - 1 - round(0.8 * 49)
    assert np.all(img[line] == bp.LIMIT)
    tall = bp.error_bars(np.array([0.0, 2.0]), 1.0, (40, 50))
    assert np.any(tall[: line, 30] != bp.BACK), "an error over the tolerance crosses the line"
    assert np.all(img[: line, :] == bp.BACK), "passing bars stay under it"
    assert np.allclose(bp.element_error(np.zeros((3, 2)), np.array([[0, 1], [2, 0], [0, 0.5]])), [1, 2, 0.5])


def test_the_reference_view_draws_a_buffer_check_as_points(ctx):
    from viewer.ui.reference_view import POINT_LABELS, ReferenceView

    rv = ReferenceView()
    rv._metric = MaxDistance(0.5)
    e = np.random.default_rng(1).normal(size=(20, 4))
    e[:, 3] += 3.0
    rv._upload(ctx, e, e + 0.01, None)
    try:
        assert rv.labels is POINT_LABELS and len(rv._textures) == 3
        assert rv.heat_limit == 0.5 and abs(rv.heat_max - 0.01) < 1e-9
        rv._upload(ctx, np.zeros((8, 8, 3)), np.zeros((8, 8, 3)), None)
        assert rv.labels is not POINT_LABELS, "an image check keeps its three images"
    finally:
        rv.close()
