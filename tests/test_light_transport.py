"""viewer.light_transport, the numpy light transport both path tracers' CPU references stand on: the
Cornell room's options (material rows for the floor and the tall block, the light's size), the shared
camera and the one-bounce step of the tracer."""

from __future__ import annotations

import numpy as np
import pytest

from demos.path_tracing.scene import cornell_box
from viewer.light_transport import (
    CORNELL_EYE,
    CORNELL_FOV,
    GLOSSY,
    LAMBERT,
    MIRROR,
    TRAY_KS,
    WHITE,
    SceneTracer,
    camera_of,
    camera_rays,
    cornell_room,
)

GLOSSY_ROW = (GLOSSY, (0.5, 0.4, 0.3), 0.6, 25.0, (0.0, 0.0, 0.0))
MIRROR_ROW = (MIRROR, WHITE, 0.7, 60.0, (0.0, 0.0, 0.0))
FLOOR, TALL = slice(0, 2), slice(22, 32)  # the floor's two triangles and the tall block's ten


def _normals(room: dict) -> np.ndarray:
    c = room["corners"]
    n = np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])
    return n / np.linalg.norm(n, axis=1, keepdims=True)


@pytest.mark.parametrize("light", ["ceiling", "up", "tray"])
def test_material_rows_go_to_the_floor_and_the_tall_block_only(light):
    plain = cornell_room(light)
    room = cornell_room(light, floor=GLOSSY_ROW, tall_block=MIRROR_ROW)
    np.testing.assert_array_equal(room["corners"], plain["corners"])  # the geometry does not move
    rows = {k: (int(room["kind"][m]), tuple(room["albedo"][m]), float(room["ks"][m]), float(room["gloss"][m]))
            for k, m in (("floor", 4), ("tall", 5))}
    assert rows["floor"] == (GLOSSY, (0.5, 0.4, 0.3), 0.6, 25.0)
    assert rows["tall"] == (MIRROR, WHITE, 0.7, 60.0)
    assert (room["material"][FLOOR] == 4).all() and (room["material"][TALL] == 5).all()
    others = np.ones(len(room["material"]), dtype=bool)
    others[FLOOR] = others[TALL] = others[32:] = False  # [32:]: the tray, whose row moves up one
    np.testing.assert_array_equal(room["material"][others], plain["material"][others])
    assert (plain["material"][TALL] == 0).all() and len(plain["kind"]) == 5 + (light == "tray")
    if light == "tray":  # the tray's mirror comes after the tall block's row
        assert room["kind"][room["material"][-1]] == MIRROR and room["ks"][room["material"][-1]] == TRAY_KS
        assert room["material"][-1] == 6


def test_a_floor_given_by_name_is_the_bidirectional_rule():
    glossy, lambert = cornell_room(floor="glossy", ks=0.3, gloss=9.0), cornell_room(floor="lambert", ks=0.3)
    assert (glossy["kind"][4], glossy["ks"][4], glossy["gloss"][4]) == (GLOSSY, 0.3, 9.0)
    assert (lambert["kind"][4], lambert["ks"][4], lambert["gloss"][4]) == (LAMBERT, 0.0, 1.0)


@pytest.mark.parametrize("light", ["ceiling", "up"])
@pytest.mark.parametrize("size", [0.5, 1.0, 2.0])
def test_the_light_scales_about_its_centre_and_keeps_its_power(light, size):
    one, room = cornell_room(light), cornell_room(light, light_size=size)
    assert room["areas"].sum() == pytest.approx(one["areas"].sum() * size ** 2, rel=1e-12)
    np.testing.assert_allclose(room["emission"][3] * size ** 2, one["emission"][3], rtol=1e-12)
    lit = room["corners"][room["emitters"]].reshape(-1, 3)
    np.testing.assert_allclose(lit.mean(axis=0), one["corners"][one["emitters"]].reshape(-1, 3).mean(axis=0))
    np.testing.assert_allclose(np.ptp(lit, axis=0), [0.130 * size, 0.0, 0.105 * size], atol=1e-12)
    np.testing.assert_array_equal(_normals(room)[room["emitters"]], _normals(one)[one["emitters"]])


def test_the_path_tracers_box_is_the_shared_room():
    """demos/path_tracing's Cornell box is cornell_room with its material rows: the same triangles, the same
    light; 6 rows (the tall block's own), Lambert rows keeping the demo's gloss (the shader never reads it)."""
    box, room = cornell_box("glossy", "mirror", 0.4, 12.0, 1.5), cornell_room(light_size=1.5)
    np.testing.assert_array_equal(box["corners"], room["corners"])
    np.testing.assert_array_equal(box["areas"], room["areas"])
    np.testing.assert_array_equal(box["emission"][:4], room["emission"][:4])
    assert box["kind"].tolist() == [LAMBERT, LAMBERT, LAMBERT, LAMBERT, GLOSSY, MIRROR]
    assert box["ks"][4:].tolist() == [0.4, 0.4] and box["gloss"][4:].tolist() == [12.0, 12.0]
    assert cornell_box()["gloss"][4:].tolist() == [60.0, 60.0] and cornell_box()["ks"][4:].tolist() == [0.0, 0.0]


def test_the_default_camera_is_the_published_one():
    cam = camera_of({})
    np.testing.assert_allclose(cam.eye, CORNELL_EYE, atol=1e-12)
    assert cam.fov == CORNELL_FOV
    moved = camera_of({"camera": {"yaw": 150.0, "distance": 2.0}})
    assert (moved.yaw, moved.distance) == (150.0, 2.0)


def test_camera_rays_go_through_the_pixels_from_the_eye():
    """Through the centre of the middle pixel: straight along +z; the top-left pixel's ray goes up and to
    the image's left (+x, the camera looks along +z with +y up); both edges at ``fov/2`` off the axis."""
    cam = camera_of({})
    w, h = 5, 3
    o, d = camera_rays(cam, (w, h), np.array([7, 0, 14, 2]), np.array([[0.5, 0.5], [0.5, 0.5], [0.5, 0.5],
                                                                       [0.5, 0.0]]))
    np.testing.assert_allclose(o, np.broadcast_to(cam.eye, (4, 3)))
    np.testing.assert_allclose(np.linalg.norm(d, axis=1), 1.0)
    np.testing.assert_allclose(d[0], [0.0, 0.0, 1.0], atol=1e-12)
    assert d[1, 0] > 0 and d[1, 1] > 0 and d[2, 0] < 0 and d[2, 1] < 0  # top left, bottom right
    half = np.radians(CORNELL_FOV) / 2  # fov spans the shorter side (h): the top edge is at fov/2
    assert np.arctan2(d[3, 1], d[3, 2]) == pytest.approx(half, rel=1e-9)


def test_hits_keep_the_rows_that_hit_and_their_points():
    tr = SceneTracer(cornell_room())
    rng = np.random.default_rng(5)
    o = np.tile([0.278, 0.27, 0.28], (40, 1))
    d = rng.normal(size=(40, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    d[:, 2] = np.abs(d[:, 2])  # the box is open at the front (z = 0): into the box
    o[::4] = [0.278, 0.27, -1.0]  # a quarter start in front of the open box, looking away from it
    d[::4] = [0.0, 0.0, -1.0]
    alive = np.arange(3, 40)
    rows, t, tri, x, ng, mat = tr.hits(o, d, alive)
    expected = alive[alive % 4 != 0]
    np.testing.assert_array_equal(rows, expected)
    t0, tri0 = tr.nearest(o[expected], d[expected])
    np.testing.assert_array_equal(t, t0)
    np.testing.assert_array_equal(tri, tri0)
    np.testing.assert_allclose(x, o[rows] + t[:, None] * d[rows])
    np.testing.assert_array_equal(ng, tr.normal[tri])
    np.testing.assert_array_equal(mat, tr.s["material"][tri])
    np.testing.assert_allclose(np.einsum("ij,ij->i", x - tr.p0[tri], ng), 0.0, atol=1e-12)  # on the plane
