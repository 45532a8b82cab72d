"""The UI cache's pure parts (viewer/ui/ui_cache.py): the composited rects never overlap."""

from __future__ import annotations

import numpy as np

from viewer.ui.ui_cache import disjoint


def _paint(rects, size=(60, 40)):
    img = np.zeros(size[::-1], int)
    for x, y, w, h in rects:
        img[y:y + h, x:x + w] += 1
    return img


def test_overlapping_windows_are_composited_once_each_pixel():
    menu, left, tip = (0, 30, 60, 10), (0, 0, 20, 31), (10, 5, 30, 12)  # a tooltip over the panel's edge
    parts = disjoint([menu, left, tip])
    once = _paint(parts)
    assert once.max() == 1, "no pixel is blended twice"
    assert np.array_equal(once > 0, _paint([menu, left, tip]) > 0), "the same area as the windows"
    assert disjoint([(0, 0, 5, 5), (10, 10, 5, 5)]) == [(0, 0, 5, 5), (10, 10, 5, 5)]
