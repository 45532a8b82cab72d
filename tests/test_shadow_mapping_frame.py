"""The shadow-mapping demo's displayed picture on the CPU (scene.frag's shading, the inset's layout and
grey) and its pixel explanations."""

from __future__ import annotations

import numpy as np

from demos.shadow_mapping import DEMO
from demos.shadow_mapping.frame import depth_range, inset_grey, inset_rects, overlay_mask
from demos.shadow_mapping.light import light_of
from demos.shadow_mapping.reference import AMBIENT, DIFFUSE, ground_checker, shade, spot_cone
from demos.shadow_mapping.scene import OBJECT_NAMES, build_scene


def test_spot_cone_is_full_inside_and_zero_outside():
    pos, target = (0.0, 5.0, 0.0), (0.0, 0.0, 0.0)
    pts = np.array([[0.0, 0.0, 0.0], [5 * np.tan(np.radians(25)), 0.0, 0.0], [4.0, 0.0, 0.0]])
    c = spot_cone("spot", pos, target, 70.0, pts)
    assert c[0] == 1.0 and c[1] == 1.0 and c[2] == 0.0  # 25° < 0.85·35°; 38.7° > 35°
    edge = np.array([[5 * np.tan(np.radians(0.925 * 35)), 0.0, 0.0]])  # half-way between the two cosines
    assert 0.0 < spot_cone("spot", pos, target, 70.0, edge)[0] < 1.0
    assert np.all(spot_cone("directional", pos, target, 70.0, pts) == 1.0)


def test_ground_checker_alternates_on_the_ground_only():
    up = np.tile([0.0, 1.0, 0.0], (4, 1))
    pts = np.array([[0.25, 0.0, 0.25], [0.75, 0.0, 0.25], [-0.25, 0.0, 0.25], [0.75, 1.0, 0.25]])
    assert ground_checker(pts, up).tolist() == [1.0, 0.9, 0.9, 1.0]  # the last: a box top, not the ground
    assert ground_checker(pts[1:2], np.array([[1.0, 0.0, 0.0]]))[0] == 1.0


def test_shade_is_ambient_plus_lambert_times_visibility():
    albedo = np.array([[0.5, 0.4, 0.2]])
    lit = shade(albedo, np.array([0.6]), np.array([1.0]), np.array([1.0]))
    dark = shade(albedo, np.array([0.6]), np.array([0.0]), np.array([1.0]))
    assert np.allclose(lit, (albedo * (AMBIENT + DIFFUSE * 0.6)) ** (1 / 1.15))
    assert np.allclose(dark, (albedo * AMBIENT) ** (1 / 1.15))
    assert np.allclose(shade(albedo, np.array([-0.3]), np.array([1.0]), np.array([1.0])), dark)  # max(N·L, 0)
    assert shade(np.ones((1, 3)), np.ones(1), np.ones(1), np.ones(1)).max() == 1.0  # 8-bit targets clamp


def test_face_labels_separate_objects_and_flat_faces():
    scene = build_scene()
    labels = scene.face_labels()
    assert len(np.unique(labels)) == 1 + 6 + 6 + 1 + 1 == len(OBJECT_NAMES) + 10
    first, count = scene.object_ranges[3]  # the sphere: one smooth surface
    assert len(np.unique(labels[first:first + count])) == 1


def test_inset_layout_and_grey():
    panel, border, map_vp = inset_rects((0, 0, 480, 320), 128)
    assert panel == border == (480 - 136 - 8, 320 - 128 - 16, 136, 136) and map_vp == (340, 180, 128, 128)
    panel, _, _ = inset_rects((10, 20, 480, 320), 128, band=30, bar_w=50)
    assert panel[0] + panel[2] == 10 + 480 - 8 and panel[3] == 30 + 136
    values = DEMO.schema.defaults()
    lo, hi = depth_range(light_of(values))
    assert 2.0 <= lo < hi <= 16.0
    grey = inset_grey(values, np.array([[0.5, 0.5], [0.001, 0.001]]))
    assert 0.15 <= grey[0, 0] <= 1.0 and np.allclose(grey[1], (0.10, 0.13, 0.25))  # corner: no surface


def test_overlay_mask_follows_show_frustum():
    values = DEMO.schema.defaults()
    cam = DEMO.new_camera()
    vp = cam.projection(1.5) @ cam.view()
    assert overlay_mask(values, vp, (120, 80)).any()
    assert not overlay_mask(values.with_(show_frustum=False), vp, (120, 80)).any()


def test_explain_names_the_steps_and_agrees_with_the_picture(ctx, shaders):
    from viewer.explain import pixel_of
    from viewer.render import instantiate, render_image

    inst = instantiate(ctx, DEMO, shaders)
    try:
        cam = DEMO.new_camera()
        img = render_image(ctx, inst.demo, (240, 160), camera=cam, labels=False)
        scene_px = inst.demo.explain((120, 110), (240, 160), cam)
        labels = [s.label for s in scene_px.steps]
        assert labels[0].startswith("the camera ray") and any("slope-scaled bias" in x for x in labels)
        assert any("shadow ray" in x for x in labels) and labels[-1] == "the displayed colour"
        assert scene_px.agrees(pixel_of(img, (120, 110)))
        inset_px = inst.demo.explain((205, 30), (240, 160), cam)
        assert inset_px.steps[0].label.startswith("the inset") and inset_px.agrees(pixel_of(img, (205, 30)))
        background = inst.demo.explain((2, 2), (240, 160), cam)
        assert np.allclose(background.value, (0.11, 0.12, 0.15))
    finally:
        inst.release()
