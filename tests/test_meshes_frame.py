"""meshes: the displayed frame's CPU reference, its checks seen to fail, and explain."""

from __future__ import annotations

import numpy as np

from demos.meshes import DEMO, scene
from demos.meshes import frame as fr
from demos.meshes import reference as ref
from demos.meshes.checks import check_camera
from viewer.check_run import run_check


def _values(**kw):
    v = DEMO.schema.defaults()
    v.update(kw)
    return v


def test_split_rect_puts_the_tables_beside_or_below():
    assert scene.split_rect(400, 200, "lecture") == ((0, 0, 200, 200), (200, 0, 200, 200))
    assert scene.split_rect(200, 400, "lecture") == ((0, 0, 200, 220), (0, 220, 200, 180))
    assert scene.split_rect(200, 400, "loop", 10) == ((0, 0, 200, 390), None)


def test_frame_reference_shades_each_face_by_two_sided_lambert():
    v = _values(mode="catmull_clark", cc_mesh="cube", level=0, show_cage=False, show_wireframe=False)
    f = fr.frame_reference(v, (96, 64), check_camera(), overlays=False)
    cov = f.raster.covered
    assert cov.sum() > 500 and not f.ignore.any()
    light = ref.light_direction(check_camera().eye, check_camera().view())
    n = ref.face_normals(f.view.vertices, f.view.triangles)
    expect = np.clip(np.asarray(ref.SURFACE) * (ref.AMBIENT + ref.DIFFUSE * np.abs(n @ light))[:, None], 0, 1)
    np.testing.assert_allclose(f.image[cov], expect[f.raster.tri_id[cov]])
    np.testing.assert_allclose(f.image[~cov], np.broadcast_to(ref.BACKGROUND, f.image[~cov].shape))


def test_overlay_distance_is_positive_on_a_drawn_segment_only():
    view = scene.build_view(_values(mode="lecture"))
    vp = fr.view_projection(check_camera(), (200, 200))
    a = fr._project(vp, view.vertices[:1], (200, 200))[0][0]
    d = fr.overlay_distance(view, vp, (200, 200), np.array([a[0], 1.0]), np.array([a[1], 1.0]))
    assert d[0] > 0 and d[1] < 0  # on a vertex dot; the view's corner is far from everything


def test_frame_check_fails_when_the_clamp_starts_above_zero(ctx, broken_shaders):
    """A clamp from 0.1 lifts the blue of the selected face edge-on to the light (the orbited camera)."""
    lib = broken_shaders.edit("meshes/surface.vert", "lambert), 0.0, 1.0);", "lambert), 0.1, 1.0);")
    r = run_check(ctx, DEMO, {c.name: c for c in DEMO.checks}["frame_lecture_tall"], lib)
    assert not r.passed and not r.error and r.value > 0.01, (r.value, r.error)


def test_explain_names_the_face_and_the_lambert_terms(ctx, shaders):
    from viewer.render import instantiate, render_image

    inst = instantiate(ctx, DEMO, shaders)
    try:
        cam = DEMO.new_camera()
        render_image(ctx, inst.demo, (480, 320), camera=cam, labels=False)
        e = inst.demo.explain((120, 160), (480, 320), cam)
        face = next(s for s in e.steps if "face-vertex table" in s.label)
        lam = next(s for s in e.steps if "Lambert" in s.label)
        assert "vertex indices" in face.values and np.allclose(e.value, lam.values["c"])
        table = inst.demo.explain((400, 160), (480, 320), cam)  # the lecture's tables, right half
        assert table.value is None and table.steps
    finally:
        inst.release()
