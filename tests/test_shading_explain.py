"""The shading demo explains its pixels: Gouraud's interpolated vertex colours, Phong's per-pixel terms."""

from __future__ import annotations

import numpy as np
import pytest

from demos.shading import DEMO
from demos.shading.explain import explain_pixel


@pytest.mark.parametrize("mode", ["gouraud", "phong", "flat"])
def test_a_surface_pixel_is_explained_by_its_modes_evaluation(mode):
    v = DEMO.schema.defaults()
    v.set("left_mode", mode)
    e = explain_pixel(v, (120, 170), (480, 320), DEMO.new_camera())
    assert e.value is not None and not e.edge
    if mode == "gouraud":
        step = next(s for s in e.steps if s.label.startswith("Gouraud:"))
        assert step.values["C"] == pytest.approx(e.value)
    else:
        total = next(s for s in e.steps if s.label.startswith("the sum"))
        assert total.values["clamped"] == pytest.approx(e.value, abs=1e-9)
        lights = [s for s in e.steps if s.label.startswith("light ")]
        ambient = next(s for s in e.steps if s.label == "ambient term").values["k_a i_a"]
        parts = sum(s.values.get("diffuse", 0) + s.values.get("specular", 0) for s in lights)
        assert np.clip(ambient + parts, 0, 1) == pytest.approx(e.value, abs=1e-9)


def test_background_and_divider():
    v = DEMO.schema.defaults()
    cam = DEMO.new_camera()
    assert explain_pixel(v, (3, 3), (480, 320), cam).steps
    d = explain_pixel(v, (239, 100), (480, 320), cam)
    assert d.value is not None and d.steps
