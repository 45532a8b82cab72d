"""The texture-mapping view's CPU picture (demos/texture_mapping/frame.py) and its explanation: no GL."""

from __future__ import annotations

import numpy as np
import pytest

from demos.texture_mapping import TextureMappingDemo
from demos.texture_mapping import reference as ref
from demos.texture_mapping.explain import explain_pixel
from demos.texture_mapping.frame import BG, LIGHT, frame_pixels, inset_layout, probe_footprint, sample, surface
from viewer.demo import Demo

SIZE = (480, 320)


def values(**kw):
    v = TextureMappingDemo.schema.defaults()
    v.update(kw)
    return v


def test_clamp_to_edge_holds_the_border_texels():
    tex = np.arange(4 * 4 * 3, dtype=np.float64).reshape(4, 4, 3)
    uv = np.array([[-0.5, 0.5], [1.7, 0.125], [0.125, 0.125]])
    near = sample(values(wrap="clamp", filter="nearest"), tex, uv)
    assert near[0].tolist() == tex[2, 0].tolist() and near[1].tolist() == tex[0, 3].tolist()
    lin = sample(values(wrap="clamp", filter="linear"), tex, uv)
    assert lin[2] == pytest.approx(tex[0, 0])  # a texel centre: that texel alone
    assert lin[1] == pytest.approx(tex[0, 3])  # beyond the edge: the border texel
    rep = sample(values(wrap="repeat", filter="linear"), tex, uv)
    assert rep[2] == pytest.approx(ref.sample_bilinear(tex, uv[2:])[0])


def test_inset_layout_is_the_top_right_square():
    lay = inset_layout(SIZE, 2.0)
    x, y, side, side2 = lay["rect"]
    assert side == side2 == int(0.42 * 320) and x + side == 480 - 6 and y + side == 320 - 6
    assert lay["pad"] == pytest.approx(0.24)


def test_surface_uv_is_the_probe_footprints_centre():
    v = values(tilt=60.0, repeat=2)
    col, row = 200, 180
    s = surface(v, SIZE, np.array([col]), np.array([row]))
    fp = probe_footprint(values(tilt=60.0, repeat=2, probe=((col + 0.5) / 480, (row + 0.5) / 320)), SIZE)
    assert s["covered"][0] and s["uv"][0] == pytest.approx(fp[0], abs=1e-9)


def test_the_projector_shades_the_floor_by_its_normal():
    v = values(scene="projector", cam_yaw=-25.0, cam_pitch=28.0, cam_distance=6.5)
    s = surface(v, SIZE, np.array([200]), np.array([250]))
    assert s["covered"][0] and abs(s["normal"][0][1]) == pytest.approx(1.0)
    assert s["shade"][0] == pytest.approx(0.55 + 0.45 * LIGHT[1])


def test_frame_pixels_know_the_background_the_surface_and_the_inset():
    f = frame_pixels(values(), SIZE, np.array([5, 240, 400, 472]), np.array([315, 200, 60, 10]))
    assert f["part"].tolist() == [0, 1, 2, 3]
    assert np.allclose(f["color"][0], BG)


def test_explain_steps_are_the_lectures_and_affine_skips_the_division():
    v = values(tilt=60.0)
    e = explain_pixel(v, (200, 200), SIZE)
    by_label = {s.label: s for s in e.steps}
    persp = by_label["perspective-correct weights (GL's smooth)"].values["lambda'"]
    lam = next(s for s in e.steps if s.formula == r"\lambda_i = A_i / A").values["lambda"]
    assert sum(persp) == pytest.approx(1.0) and not np.allclose(persp, lam)
    a = explain_pixel(values(tilt=60.0, interpolation="affine"), (200, 200), SIZE)
    assert any(s.label.startswith("affine interpolation") for s in a.steps)
    assert e.value is not None and e.tolerance == pytest.approx(2 / 255)
    assert explain_pixel(v, (5, 315), SIZE).steps[-2].label == "no triangle covers the pixel"


def test_the_demo_explains():
    assert TextureMappingDemo.explain is not Demo.explain
