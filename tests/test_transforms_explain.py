"""The transforms demo explains its pixels: the view's M, the point through M, its normal by (M⁻¹)ᵀ."""

from __future__ import annotations

import numpy as np
import pytest

from demos.transforms import DEMO, scene
from demos.transforms import reference as ref
from demos.transforms.explain import explain_pixel, view_picture


def _object_pixel(v, view: int, size=(480, 320)):
    r = scene.split((0, 0, *size), scene.view_count(v.mode))[view]
    pic = view_picture(v, view, DEMO.new_camera(), (r[2], r[3]), size[1] / 540)
    rows, cols = np.nonzero(pic["raster"].covered & ~pic["edge"])
    i = len(rows) // 2
    return (r[0] + cols[i], size[1] - (r[1] + r[3]) + rows[i]), pic["image"][rows[i], cols[i]]


@pytest.mark.parametrize("mode", ["order", "normals"])
def test_an_object_pixel_is_explained_by_m_and_the_normal_matrix(mode):
    v = DEMO.schema.defaults()
    v.set("mode", mode)
    view = 1 if mode == "normals" else 0
    pixel, colour = _object_pixel(v, view)
    e = explain_pixel(v, pixel, (480, 320), DEMO.new_camera())
    assert e.value == pytest.approx(colour) and not e.edge
    steps = {s.label.split(" (")[0]: s for s in e.steps}
    M = scene.model_matrix(v, view)
    world = next(s for s in e.steps if s.label.startswith("to world")).values["p_world"]
    p = next(s for s in e.steps if s.label.startswith("the surface point")).values["p"]
    assert world == pytest.approx(ref.transform_points(M, p[None, :])[0])
    normal_step = next(s for s in e.steps if "normal" in s.label and s.formula.startswith("n_"))
    expected_n = M[:3, :3] if mode == "normals" else ref.normal_matrix(M)
    assert normal_step.values["N"] == pytest.approx(expected_n)
    assert "Lambert" in e.steps[-1].label and steps


def test_background_and_divider_are_explained_too():
    v = DEMO.schema.defaults()
    cam = DEMO.new_camera()
    e = explain_pixel(v, (5, 5), (480, 320), cam)
    assert e.value == pytest.approx(scene.BACKGROUND) and e.steps
    left = scene.split((0, 0, 480, 320), 2)[0]
    d = explain_pixel(v, (left[2], 100), (480, 320), cam)
    assert d.value == pytest.approx(scene.DIVIDER)
