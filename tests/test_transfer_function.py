"""The transfer-function demo: compositing, classification, reconstruction and ray-casting
references, the volume loader's errors, the editor, and its GPU checks seen to fail."""

from __future__ import annotations

import numpy as np
import pytest

from demos.transfer_function import (
    DEMO,
    VolumeError,
    composite_back_to_front,
    composite_front_to_back,
    cpu_image,
    load_volume,
    marschner_lobb,
    opacity_correction,
    piecewise_linear,
    ray_box,
    sample_nearest,
    sample_trilinear,
    tf_lut,
    transfer_function,
)
from demos.transfer_function.editor import editor_geometry, editor_layout, hit_opacity_node
from demos.transfer_function.presets import PRESETS
from demos.transfer_function.raycast import generate_rays, sample_count
from demos.transfer_function.reference import to_uint8
from demos.transfer_function.volumes import downsample, get_volume, marschner_lobb_volume
from viewer.check_run import run_check
from viewer.params import ParamError
from viewer.render import instantiate, render_image
from viewer.shaders import ShaderLibrary

RNG = np.random.default_rng(7)


# --- compositing -------------------------------------------------------------------------------

@pytest.mark.parametrize("composite", [composite_front_to_back, composite_back_to_front])
def test_one_opaque_sample_hides_everything_behind(composite):
    colors = np.array([[0.2, 0.4, 0.6], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    c, a = composite(colors, np.array([1.0, 0.7, 0.3]))
    assert a == pytest.approx(1.0)
    np.testing.assert_allclose(c, [0.2, 0.4, 0.6], atol=1e-15)


@pytest.mark.parametrize("composite", [composite_front_to_back, composite_back_to_front])
def test_two_half_transparent_samples(composite):
    # C = α1 c1 + (1 - α1) α2 c2 = 0.5 c1 + 0.25 c2, A = 1 - (1 - α1)(1 - α2) = 0.75
    c1, c2 = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    c, a = composite(np.stack([c1, c2]), np.array([0.5, 0.5]))
    np.testing.assert_allclose(c, 0.5 * c1 + 0.25 * c2, atol=1e-15)
    assert a == pytest.approx(0.75)


def test_front_to_back_equals_back_to_front_on_random_rays():
    colors = RNG.random((7, 5, 40, 3))
    alphas = RNG.random((7, 5, 40)) ** 3
    f_c, f_a = composite_front_to_back(colors, alphas)
    b_c, b_a = composite_back_to_front(colors, alphas)
    assert f_c.shape == (7, 5, 3) and f_a.shape == (7, 5)
    np.testing.assert_allclose(f_c, b_c, atol=1e-12)
    np.testing.assert_allclose(f_a, b_a, atol=1e-12)
    # the closed form I(D) = Σ c_i α_i Π_{j<i} (1 - α_j) (samples from the eye)
    trans = np.cumprod(np.concatenate([np.ones((7, 5, 1)), 1 - alphas[..., :-1]], axis=-1), axis=-1)
    np.testing.assert_allclose(f_c, np.sum((trans * alphas)[..., None] * colors, axis=-2), atol=1e-12)


def test_early_termination_skips_samples_once_opaque_enough():
    colors = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    c, a = composite_front_to_back(colors, np.array([0.6, 0.5]), termination=0.5)
    np.testing.assert_allclose(c, [0.6, 0.0, 0.0])
    assert a == pytest.approx(0.6)
    c, a = composite_front_to_back(colors, np.array([0.6, 0.5]), termination=1.0)
    assert a == pytest.approx(0.8)


def test_compositing_rejects_mismatched_shapes():
    with pytest.raises(ValueError, match="colours must be"):
        composite_front_to_back(np.zeros((4, 3)), np.zeros(5))


def test_opacity_correction():
    a = np.array([0.0, 0.3, 0.9, 1.0])
    np.testing.assert_allclose(opacity_correction(a, 0.005, 0.005), a)
    # two half steps transmit what one full step does: (1 - α')² = 1 - α
    half = opacity_correction(a, 0.0025, 0.005)
    np.testing.assert_allclose(1 - (1 - half) ** 2, a, atol=1e-12)
    assert opacity_correction(1.0, 0.1, 0.005) == 1.0
    with pytest.raises(ValueError, match="must be positive"):
        opacity_correction(a, 0.0, 0.005)


# --- transfer functions --------------------------------------------------------------------------

def test_transfer_function_at_and_between_nodes():
    opacity = np.array([[0.2, 0.0], [0.6, 0.8], [1.0, 0.4]])
    colors = np.array([[0.0, 1.0, 0.0, 0.0], [1.0, 0.0, 0.0, 1.0]])
    rgba = transfer_function(np.array([0.2, 0.6, 1.0, 0.4, 0.8, 0.0, 0.1]), opacity, colors)
    np.testing.assert_allclose(rgba[:, 3], [0.0, 0.8, 0.4, 0.4, 0.6, 0.0, 0.0])  # clamped below 0.2
    np.testing.assert_allclose(rgba[3, :3], [0.6, 0.0, 0.4])  # colour at 0.4, linear from red to blue
    assert rgba.shape == (7, 4)


def test_nodes_out_of_order_duplicates_and_single_node():
    shuffled = np.array([[1.0, 0.4], [0.2, 0.0], [0.6, 0.8]])
    np.testing.assert_allclose(piecewise_linear([0.4, 0.8], shuffled)[:, 0], [0.4, 0.6])
    step = np.array([[0.0, 0.0], [0.5, 0.0], [0.5, 1.0], [1.0, 1.0]])  # a step at 0.5, right-continuous
    np.testing.assert_allclose(piecewise_linear([0.49, 0.5, 0.51], step)[:, 0], [0.0, 1.0, 1.0])
    np.testing.assert_allclose(piecewise_linear([0.0, 0.3, 1.0], [[0.7, 0.25]])[:, 0], 0.25)
    with pytest.raises(ValueError, match="non-empty"):
        piecewise_linear([0.5], np.zeros((0, 2)))


def test_lut_hits_the_ends_exactly_and_follows_the_function():
    opacity, colors = PRESETS["frog_tissues"]
    lut = tf_lut(opacity, colors, 4096)
    np.testing.assert_allclose(lut[0], transfer_function(0.0, opacity, colors))  # air stays transparent
    assert lut[0, 3] == 0.0
    # what the GPU reads: entry i at value i / (N - 1), linear in between
    v = RNG.random(5000)
    read = np.stack([np.interp(v, np.linspace(0, 1, 4096), lut[:, c]) for c in range(4)], axis=-1)
    assert np.abs(read - transfer_function(v, opacity, colors)).max() < 1 / 255


# --- sampling and reconstruction ---------------------------------------------------------------

def _centres(shape):
    nz, ny, nx = shape
    k, j, i = np.meshgrid(np.arange(nz), np.arange(ny), np.arange(nx), indexing="ij")
    return np.stack([(i + 0.5) / nx, (j + 0.5) / ny, (k + 0.5) / nz], axis=-1)


def test_sample_trilinear_at_voxel_centres_returns_voxels():
    vol = RNG.random((4, 5, 6))
    np.testing.assert_allclose(sample_trilinear(vol, _centres(vol.shape)), vol, atol=1e-14)
    np.testing.assert_array_equal(sample_nearest(vol, _centres(vol.shape)), vol)
    rgba = RNG.random((4, 5, 6, 4))
    np.testing.assert_allclose(sample_trilinear(rgba, _centres(vol.shape)), rgba, atol=1e-14)


def test_sample_trilinear_matches_scipy_with_the_texel_centre_shift():
    from scipy.ndimage import map_coordinates

    vol = RNG.random((7, 9, 11))
    pts = RNG.uniform(-0.2, 1.2, size=(2000, 3))  # outside [0, 1] too: CLAMP_TO_EDGE = mode 'nearest'
    nz, ny, nx = vol.shape
    coords = np.stack([pts[:, 2] * nz - 0.5, pts[:, 1] * ny - 0.5, pts[:, 0] * nx - 0.5])
    expected = map_coordinates(vol, coords, order=1, mode="nearest")
    np.testing.assert_allclose(sample_trilinear(vol, pts), expected, atol=1e-12)


def test_sample_nearest_picks_the_voxel_containing_the_point():
    vol = np.arange(24, dtype=np.float64).reshape(2, 3, 4)
    assert sample_nearest(vol, np.array([0.99, 0.01, 0.6])) == vol[1, 0, 3]
    assert sample_nearest(vol, np.array([-3.0, 2.0, 0.2])) == vol[0, 2, 0]


# --- rays ------------------------------------------------------------------------------------------

def test_ray_box_slab_method():
    o = np.array([[0.0, 0.0, 3.0], [0.0, 0.0, 0.0], [2.0, 0.0, 3.0]])
    d = np.array([[0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    t0, t1 = ray_box(o, d, (-0.5, -0.5, -0.5), (0.5, 0.5, 0.5))
    assert (t0[0], t1[0]) == pytest.approx((2.5, 3.5))
    assert (t0[1], t1[1]) == pytest.approx((0.0, 0.5))  # the eye inside the box starts at 0
    assert t1[2] <= t0[2]  # a miss
    assert list(sample_count(t0, t1, 0.25)) == [4, 2, 0]  # midpoints 0.125, 0.375, ... inside


def test_rays_pass_through_pixel_centres():
    cam = DEMO.new_camera()
    view, proj = cam.view(), cam.projection(2.0)
    eye, dirs = generate_rays(view, proj, (4, 2))
    np.testing.assert_allclose(eye, cam.eye)
    p = np.concatenate([eye + dirs[0, 0], [1.0]]) @ (proj @ view).T
    ndc = p[:2] / p[3]
    np.testing.assert_allclose(ndc, [2 * 0.5 / 4 - 1, 2 * 1.5 / 2 - 1], atol=1e-12)  # top-left pixel


def test_marschner_lobb_known_values():
    # ρ(0,0,0): ρ_r(0) = cos(12π) = 1, so (1 - 0 + 0.25·2) / 2.5 = 0.6; at z = 1: (0 + 0.5) / 2.5 = 0.2
    assert marschner_lobb(0.0, 0.0, 0.0) == pytest.approx(0.6)
    assert marschner_lobb(0.0, 0.0, 1.0) == pytest.approx(0.2)
    # ρ_r(1) = cos(2π·6·cos(π/2)) = cos(0) = 1 as well
    assert marschner_lobb(1.0, 0.0, 0.0) == pytest.approx(0.6)
    vol = marschner_lobb_volume(41)
    assert vol.data.shape == (41, 41, 41) and 0.0 <= vol.data.min() and vol.data.max() <= 1.0
    assert vol.data[20, 20, 20] == pytest.approx(0.6, abs=1e-6)  # the centre voxel sits at the origin


def test_zero_opacity_renders_the_background_and_no_nan():
    v = DEMO.schema.defaults()
    v.update({"volume": "marschner_lobb", "resolution": 12, "tf_preset": "custom",
              "opacity_nodes": [[0.3, 0.0], [0.9, 0.0]], "step": 0.05, "shading": True})
    img = cpu_image(v, (24, 16), as_float=True)
    assert np.all(np.isfinite(img))
    np.testing.assert_allclose(img, np.broadcast_to(v.background, img.shape), atol=1e-12)


def test_out_of_order_nodes_render_like_sorted_ones():
    v = DEMO.schema.defaults()
    nodes = np.array([[0.9, 0.5], [0.2, 0.0], [0.6, 0.2]])
    v.update({"volume": "marschner_lobb", "resolution": 12, "tf_preset": "custom", "opacity_nodes": nodes,
              "step": 0.04, "classification": "post"})
    a = cpu_image(v, (20, 20))
    v.set("opacity_nodes", nodes[np.argsort(nodes[:, 0])])
    np.testing.assert_array_equal(a, cpu_image(v, (20, 20)))


# --- volumes ---------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def vti(tmp_path_factory):
    import pyvista as pv

    folder = tmp_path_factory.mktemp("vol")
    grid = pv.ImageData(dimensions=(6, 5, 4))
    values = np.arange(120, dtype=np.float32)
    grid.point_data["density"] = values
    path = folder / "ramp.vti"
    grid.save(path)
    return path


def test_load_volume_orders_axes_like_a_texture(vti):
    vol = load_volume(vti)
    assert vol.data.shape == (4, 5, 6) and vol.dims == (6, 5, 4)
    assert vol.data[2, 3, 1] == 2 * 30 + 3 * 6 + 1  # x fastest in the file, [k, j, i] here
    assert vol.value_range == (0.0, 119.0) and not vol.labels


def test_load_volume_truncated(vti, tmp_path):
    bad = tmp_path / "truncated.vti"
    bad.write_bytes(vti.read_bytes()[: vti.stat().st_size // 2])
    with pytest.raises(VolumeError, match=r"truncated\.vti.*could not read"):
        load_volume(bad)


def test_load_volume_empty_and_missing(tmp_path):
    empty = tmp_path / "empty.vti"
    empty.write_bytes(b"")
    with pytest.raises(VolumeError, match=r"empty\.vti: the file is empty"):
        load_volume(empty)
    with pytest.raises(VolumeError, match=r"nowhere\.vti: no such file"):
        load_volume(tmp_path / "nowhere.vti")


def test_load_volume_wrong_format(tmp_path):
    text = tmp_path / "notes.vti"
    text.write_text("this is not a volume\n")
    with pytest.raises(VolumeError, match=r"notes\.vti"):
        load_volume(text)
    unknown = tmp_path / "scan.xyz123"
    unknown.write_text("1 2 3\n")
    with pytest.raises(VolumeError, match=r"scan\.xyz123.*could not read"):
        load_volume(unknown)


def test_load_volume_not_a_grid_and_not_scalar(tmp_path):
    import pyvista as pv

    mesh = tmp_path / "sphere.vtp"
    pv.Sphere().save(mesh)
    with pytest.raises(VolumeError, match=r"sphere\.vtp: holds a PolyData, not a uniform grid"):
        load_volume(mesh)
    grid = pv.ImageData(dimensions=(3, 3, 3))
    grid.point_data["velocity"] = np.zeros((27, 3), dtype=np.float32)
    vec = tmp_path / "vectors.vti"
    grid.save(vec)
    with pytest.raises(VolumeError, match=r"vectors\.vti: array 'velocity' has 3 components"):
        load_volume(vec)


def test_load_volume_over_the_voxel_limit(vti, monkeypatch):
    with pytest.raises(VolumeError, match=r"ramp\.vti: 6×5×4 = 120 voxels exceeds the limit of 100"):
        load_volume(vti, max_voxels=100)
    monkeypatch.setenv("CGLAB_MAX_VOLUME_SIDE", "4")  # the project-wide cap: 4³ = 64 voxels
    with pytest.raises(VolumeError, match=r"limit of 64 \(4³\).*CGLAB_MAX_VOLUME_SIDE"):
        load_volume(vti)


def test_downsample_keeps_labels_and_averages_values():
    from demos.transfer_function.volumes import Volume

    lab = Volume(np.arange(64, dtype=np.uint8).reshape(4, 4, 4), (1.0, 1.0, 2.0), (0.0, 63.0), "l", labels=True)
    small = downsample(lab, 2)
    assert small.data.shape == (2, 2, 2) and small.spacing == (2.0, 2.0, 4.0)
    assert set(small.data.ravel()) <= set(lab.data.ravel())  # picked, not averaged
    cont = Volume(np.arange(64, dtype=np.float32).reshape(4, 4, 4), (1.0,) * 3, (0.0, 63.0), "c")
    assert downsample(cont, 2).data[0, 0, 0] == pytest.approx(np.mean(cont.data[:2, :2, :2]))


def test_frog_is_downsampled_and_labels_normalised():
    vol = get_volume("frog", 40)
    assert max(vol.dims) <= 40
    labels = np.round(vol.data * 15)
    np.testing.assert_allclose(vol.data * 15, labels, atol=1e-5)  # label l at l / 15
    assert {0, 10, 13} <= set(labels.astype(int).ravel())  # air, liver, skeleton survive


def test_validate_needs_a_file_for_the_file_source(tmp_path):
    v = DEMO.schema.defaults()
    v.set("volume", "file")
    with pytest.raises(ParamError, match=r"volume=file reads the file named by volume_file, which is empty"):
        DEMO.validate(v)
    with pytest.raises(ParamError, match=r"missing\.vti does not exist"):
        v.set("volume_file", str(tmp_path / "missing.vti"))


# --- the demo on the GPU --------------------------------------------------------------------------

def test_user_file_renders(ctx, shaders, vti):
    v = DEMO.schema.defaults()
    v.update({"volume": "file", "volume_file": str(vti), "tf_preset": "ramp", "show_editor": False})
    DEMO.validate(v)
    inst = instantiate(ctx, DEMO, shaders, v)
    try:
        img = render_image(ctx, inst.demo, (64, 48))
    finally:
        inst.release()
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 20


def test_editor_hooks_return_node_updates(ctx, shaders):
    """The hooks never write the values (they are locked while a hook runs): they return one update
    of the custom nodes per event, ``{}`` for a press that only starts a drag, ``None`` outside."""
    v = DEMO.schema.defaults()
    v.update({"volume": "marschner_lobb", "resolution": 16, "tf_preset": "ramp"})
    inst = instantiate(ctx, DEMO, shaders, v)
    demo, size = inst.demo, (640, 360)
    try:
        lay = editor_layout(size)
        nodes = PRESETS["ramp"][0]
        x, y = float(lay.value_to_x(nodes[2, 0])), float(lay.alpha_to_y(nodes[2, 1]))
        assert hit_opacity_node(lay, nodes, x + 3, y - 3) == 2
        target = (lay.plot[0] + 0.7 * lay.plot[2], lay.plot[1] + 0.1 * lay.plot[3])
        with demo.values.locked("hooks return updates"):
            assert demo.mouse_press(size[0] - 5, 5, 0, size) is None  # outside the inset: the camera's
            assert demo.mouse_press(x + 3, y - 3, 0, size) == {}  # picks node 2, changes nothing yet
            updates = demo.mouse_drag(*target, 0, size)
            assert demo.mouse_release(*target, 0, size) == {}
            assert demo.mouse_drag(*target, 0, size) is None  # no drag any more
        assert set(updates) == {"tf_preset", "opacity_nodes", "color_nodes"}
        assert updates["tf_preset"] == "custom"  # editing a preset copies it into the custom nodes
        np.testing.assert_allclose(updates["opacity_nodes"][2], [0.7, 0.9], atol=1e-9)
        np.testing.assert_allclose(np.delete(updates["opacity_nodes"], 2, axis=0), np.delete(nodes, 2, axis=0))
    finally:
        inst.release()


def test_editor_drags_adds_and_deletes_nodes(ctx, shaders):
    """Through the session, as the window delivers events: it applies each update and calls
    ``changed``, which must not end the editor's own drag (a preset would)."""
    from viewer.registry import Registry
    from viewer.session import LiveDemo

    v = DEMO.schema.defaults()
    v.update({"volume": "marschner_lobb", "resolution": 16, "tf_preset": "ramp"})
    live = LiveDemo(ctx, Registry(), shaders)
    size = (640, 360)
    try:
        assert live.load(DEMO.id, v), live.fault
        lay = editor_layout(size)
        nodes = PRESETS["ramp"][0]
        x, y = float(lay.value_to_x(nodes[2, 0])), float(lay.alpha_to_y(nodes[2, 1]))
        assert not live.input("mouse_press", size[0] - 5, 5, 0, size)  # outside the inset: the camera's
        assert live.input("mouse_press", x + 3, y - 3, 0, size)
        mid = (lay.plot[0] + 0.6 * lay.plot[2], lay.plot[1] + 0.2 * lay.plot[3])
        target = (lay.plot[0] + 0.7 * lay.plot[2], lay.plot[1] + 0.1 * lay.plot[3])
        assert live.input("mouse_drag", *mid, 0, size)
        assert live.input("mouse_drag", *target, 0, size)  # the drag survived the first update
        assert live.input("mouse_release", *target, 0, size)
        assert live.fault is None, live.fault
        assert live.values.tf_preset == "custom"  # editing a preset copies it into the custom nodes
        np.testing.assert_allclose(live.values.opacity_nodes[2], [0.7, 0.9], atol=1e-9)
        # click empty plot space: a new node, dragged at once; right-click it: gone again
        empty = (lay.plot[0] + 0.4 * lay.plot[2], lay.plot[1] + 0.5 * lay.plot[3])
        assert live.input("mouse_press", *empty, 0, size)
        assert len(live.values.opacity_nodes) == 4
        below = (empty[0], empty[1] + 0.1 * lay.plot[3])
        assert live.input("mouse_drag", *below, 0, size)
        assert live.input("mouse_release", *below, 0, size)
        np.testing.assert_allclose(live.values.opacity_nodes[3], lay.to_node(*below), atol=1e-9)
        assert live.input("mouse_press", *below, 1, size)
        assert len(live.values.opacity_nodes) == 3
        # a preset chosen mid-drag ends the drag: the dragged node is no longer there
        assert live.input("mouse_press", *target, 0, size)  # node 2, where the first drag left it
        assert live.set_values({"tf_preset": "ramp"}) is None
        assert not live.input("mouse_drag", *target, 0, size)
        img = render_image(ctx, live.demo, size)
        assert img.shape == (360, 640, 3)
    finally:
        live.close()


def test_editor_geometry_is_finite_for_degenerate_nodes():
    lay = editor_layout((48, 32))  # smaller than the inset's minimum: clamped, still drawable
    same = np.array([[0.5, 0.5]] * 4)
    pos, col = editor_geometry(lay, np.zeros(128, dtype=np.int64), same, np.array([[0.5, 1.0, 0.0, 0.0]]))
    assert np.all(np.isfinite(pos)) and np.all(np.isfinite(col)) and len(pos) % 3 == 0


def test_release_frees_every_gl_object(ctx, shaders):
    v = DEMO.schema.defaults()
    v.update({"volume": "marschner_lobb", "resolution": 16})
    inst = instantiate(ctx, DEMO, shaders, v)
    render_image(ctx, inst.demo, (32, 32))
    inst.demo.values.update({"resolution": 20, "classification": "post"})
    render_image(ctx, inst.demo, (32, 32))
    n = len(inst.gl)
    assert n > 0
    inst.release()
    assert len(inst.gl) == 0


def _break(root, name: str, old: str, new: str) -> ShaderLibrary:
    """Edit ``name`` of transfer_function's shaders (a path with a folder: under shaders/, e.g. the
    DDA walk skip.glsl includes, ``common/dda.glsl``)."""
    path = name if "/" in name else f"transfer_function/{name}"
    assert (root / path).read_text().count(old) == 1, old
    return root.edit(path, old, new)


_CHECKS = {c.name: c for c in DEMO.checks}


@pytest.mark.parametrize(("name", "old", "new", "failing"), [
    ("raycast.frag", "    A += weight;", "    A += s.a;",
     ["gpu_post_front_to_back", "gpu_pre_front_to_back"]),
    ("raycast.frag", "        s.a = opacity_correction(s.a);", "", ["gpu_post_back_to_front", "gpu_pre_front_to_back"]),
    ("volume.glsl", "vec4 classify_sample(vec3 tc) {", "vec4 classify_sample(vec3 tc) {\n    tc -= 0.5 * u_voxel_tex;",
     ["gpu_post_front_to_back", "gpu_pre_back_to_front"]),
    ("volume.glsl", "    if (u_classification == 1) {", "    if (u_classification == 99) {",
     ["frog_pre_differs_from_post", "gpu_pre_front_to_back"]),
    ("raycast.frag", "if (A >= u_termination) break;  // early ray termination", "", ["gpu_early_termination"]),
    ("raycast.frag", "ray_sample(dir, t.x, n - 1 - i);", "ray_sample(dir, t.x, i);",
     ["gpu_post_back_to_front", "gpu_pre_back_to_front"]),
    ("raycast.frag", "vec4(n > 0 ? heat(", "vec4(n >= 0 ? heat(", ["skipped_cells_view"]),
    ("raycast.frag", "vec4(n > 0 ? heat(", "vec4(n > 1 ? heat(", ["skipped_cells_view"]),
], ids=["f2b_opacity_without_1_minus_A", "no_opacity_correction", "voxel_corners", "always_post",
        "no_early_termination", "b2f_walks_forwards", "heat_on_missed_rays", "one_sample_rim_as_background"])
def test_checks_fail_when_the_shader_is_wrong(ctx, broken_shaders, tmp_path, name, old, new, failing):
    lib = _break(broken_shaders, name, old, new)
    for check in failing:
        r = run_check(ctx, DEMO, _CHECKS[check], lib, artifacts=tmp_path / "art")
        assert not r.passed and not r.error, (check, r.value, r.error)
        assert {p.name for p in r.artifacts} == {"reference.png", "gpu.png", "diff.png"}


def test_lut_read_one_texel_off_is_caught(ctx, broken_shaders):
    """Reading the table one entry too far gives air the opacity of value 1/4095: a faint haze."""
    lib = _break(broken_shaders, "volume.glsl", "(clamp(value, 0.0, 1.0) * (n - 1.0) + 0.5) / n",
                 "(clamp(value, 0.0, 1.0) * (n - 1.0) + 1.5) / n")
    r = run_check(ctx, DEMO, _CHECKS["gpu_frog_post_nearest"], lib)
    assert not r.passed and not r.error and r.value > 0.02, r.value


def test_to_uint8_rounds_like_unorm8():
    assert list(to_uint8(np.array([0.0, 0.5 / 255, 0.499, 1.0, 1.5]))) == [0, 1, 127, 255, 255]


def test_render_inside_a_viewport_matches_a_full_frame(ctx, shaders):
    """The window hands the demo a viewport inside a bigger target: rays must use the view's own pixels."""
    from viewer.demo import Frame
    from viewer.gl import Target

    v = DEMO.schema.defaults()
    v.update({"volume": "marschner_lobb", "resolution": 16, "show_editor": False, "show_box": False,
              "step": 0.02})
    inst = instantiate(ctx, DEMO, shaders, v)
    target = Target(ctx, (100, 80))
    try:
        alone = render_image(ctx, inst.demo, (64, 48))
        frame = Frame(ctx=ctx, target=target.fbo, size=(100, 80), camera=DEMO.new_camera(),
                      viewport=(10, 6, 64, 48))
        frame.use()
        target.fbo.clear(0.0, 0.0, 0.0, 1.0)
        inst.demo.render(frame)
        full = target.read()  # top row first: the viewport's rows are 80-6-48 .. 80-6
        np.testing.assert_array_equal(full[80 - 6 - 48:80 - 6, 10:74], alone)
    finally:
        target.release()
        inst.release()


# --- empty-space skipping --------------------------------------------------------------------------

import itertools  # noqa: E402

from demos.transfer_function.checks import FROG_CHECK, SKIP_CASES  # noqa: E402
from demos.transfer_function.raycast import skip_counts  # noqa: E402
from demos.transfer_function.scene import cast_settings, check_camera, volume_of  # noqa: E402
from demos.transfer_function.skipping import (  # noqa: E402
    empty_cells,
    macro_walk,
    max_opacity,
    minmax_grid,
)


def test_minmax_grid_covers_each_cell_padded_by_one_voxel():
    vol = RNG.random((11, 9, 14)).astype(np.float32)
    g = minmax_grid(vol, 4)
    assert g.res.tolist() == [4, 3, 3] and g.vmin.shape == (3, 3, 4)
    for k, j, i in np.ndindex(*g.vmin.shape):
        block = vol[max(4 * k - 1, 0):4 * k + 5, max(4 * j - 1, 0):4 * j + 5, max(4 * i - 1, 0):4 * i + 5]
        assert g.vmin[k, j, i] == block.min() and g.vmax[k, j, i] == block.max(), (k, j, i)


def test_max_opacity_is_the_tables_maximum_over_the_interval():
    nodes = np.array([[0.0, 0.0], [0.3, 0.0], [0.35, 0.8], [0.4, 0.0], [0.7, 0.0], [1.0, 0.4]])
    lo = RNG.random(200)
    hi = np.minimum(lo + RNG.random(200) * 0.3, 1.0)
    got = max_opacity(lo, hi, nodes, 4096)
    table = transfer_function(np.linspace(0, 1, 4096), nodes, np.array([[0.0, 1.0, 1.0, 1.0]]))[:, 3]
    for a, b, m in zip(lo, hi, got, strict=True):
        i0, i1 = int(np.floor(a * 4095)), int(np.ceil(b * 4095))
        assert m >= table[i0:i1 + 1].max() - 1e-12  # never below what the GPU's table can return there
        dense = transfer_function(np.linspace(i0 / 4095, i1 / 4095, 20001), nodes, np.array([[0.0, 1, 1, 1]]))
        assert m == pytest.approx(dense[:, 3].max(), abs=1e-3)  # the exact maximum over the widened interval
    assert max_opacity(np.array([0.0]), np.array([0.0]), nodes)[0] == 0.0  # air stays empty
    assert max_opacity(np.array([0.31]), np.array([0.33]), nodes)[0] > 0  # inside a peak, no node inside


def test_macro_walk_visits_the_cells_the_ray_crosses_in_order():
    vol = np.zeros((16, 16, 16), np.float32)
    g = minmax_grid(vol, 4)
    empty = empty_cells(g, np.array([[0.0, 0.0], [1.0, 1.0]]))
    assert empty.all()
    bmin, bmax = np.full(3, -0.5), np.full(3, 0.5)
    size = g.world_size(bmin, bmax, (16, 16, 16))
    eye = np.array([-0.9, -0.13, 0.21])
    for _ in range(20):
        d = RNG.normal(size=3) * [0.3, 1, 1] + [1.0, 0, 0]
        d /= np.linalg.norm(d)
        t0, t1 = ray_box(eye, d, bmin, bmax)
        if t1 <= t0:
            continue
        w = macro_walk(g, empty, bmin, size, eye, d[None], np.array([t0]), np.array([1000]), 0.01)
        walked = [tuple(c) for c in w.cell[0][w.valid[0]]]
        ts = np.linspace(t0, t1, 20000)[1:-1]
        dense = np.floor((eye + ts[:, None] * d - bmin) / size).astype(int)
        seen = [tuple(dense[0])] + [tuple(c) for a, c in itertools.pairwise(dense) if (a != c).any()]
        assert walked[:len(seen)] == seen and len(walked) <= len(seen) + 1


def _case_values(preset: str):
    v = DEMO.schema.defaults()
    v.update({"tf_preset": preset, "step": 0.01, **SKIP_CASES[preset]})
    return v


@pytest.mark.parametrize("preset", list(SKIP_CASES))
def test_cpu_skipping_equals_no_skipping_and_skips(preset):
    v = _case_values(preset)
    size = (48, 48)
    on = cpu_image(v, size, as_float=True, skipping=True)
    off = cpu_image(v, size, as_float=True, skipping=False)
    np.testing.assert_array_equal(on, off)
    view, proj = check_camera(size)
    assert (skip_counts(volume_of(v).data, view, proj, size, **cast_settings(v)) > 0).mean() > 0.1  # not vacuous


def test_cpu_skipping_without_padding_loses_surfaces(monkeypatch):
    """The plant: min-max over the cell's own voxels only (no one-voxel padding) skips samples whose
    trilinear blend reaches into the neighbour cell."""
    import demos.transfer_function.raycast as rc

    v = _case_values("frog_tissues")
    off = cpu_image(v, (64, 64), as_float=True, skipping=False)
    monkeypatch.setattr(rc, "minmax_grid", lambda vol, cell: minmax_grid(vol, cell, pad=0))
    on = cpu_image(v, (64, 64), as_float=True, skipping=True)
    assert np.abs(on - off).max() > 0.1


@pytest.mark.parametrize(("name", "old", "new", "failing"), [
    ("common/dda.glsl", "    w.tmax[axis] += w.tdelta[axis];", "    w.tmax[axis] += 0.5 * w.tdelta[axis];",
     ["skipping_unchanged_frog_skeleton", "gpu_skipped_cells_equal_cpu"]),
    # a walk that leaves the grid too early only loses speed (the samples after it are all taken): the
    # skipped-cell count sees it
    ("common/dda.glsl", "w.stp[a] = d[a] > 0.0 ? 1 : -1;", "w.stp[a] = 1;", ["gpu_skipped_cells_equal_cpu"]),
    ("skip.glsl", "texelFetch(u_macro, w.cell, 0)", "texelFetch(u_macro, w.cell.zyx, 0)",
     ["skipping_unchanged_frog_tissues", "gpu_skipped_cells_equal_cpu"]),
    ("raycast.frag", "                    k = max(k, k_end);", "                    k = k_end + 1;",
     ["skipping_unchanged_frog_tissues"]),
], ids=["dda_half_step", "dda_always_forwards", "cells_read_zyx", "skips_one_too_many"])
def test_skipping_checks_fail_when_the_walk_is_wrong(ctx, broken_shaders, name, old, new, failing):
    lib = _break(broken_shaders, name, old, new)
    for check in failing:
        r = run_check(ctx, DEMO, _CHECKS[check], lib)
        assert not r.passed and not r.error, (check, r.value, r.error)


def test_skipping_checks_fail_without_padding(ctx, shaders, monkeypatch):
    import demos.transfer_function.demo as demo_mod

    monkeypatch.setattr(demo_mod, "minmax_grid", lambda vol, cell: minmax_grid(vol, cell, pad=0))
    for c in ("skipping_unchanged_frog_tissues", "skipping_unchanged_layers"):
        r = run_check(ctx, DEMO, _CHECKS[c], shaders)
        assert not r.passed and not r.error, (c, r.value, r.error)


def test_explained_skip_counts_equal_the_gpu_view(ctx, shaders):
    from viewer.explain import pixel_of

    v = DEMO.schema.defaults()
    v.update(FROG_CHECK | {"resolution": 64, "tf_preset": "frog_skeleton", "show": "skipped_cells"})
    inst = instantiate(ctx, DEMO, shaders, v)
    try:
        cam = DEMO.new_camera()
        size = (160, 120)
        img = render_image(ctx, inst.demo, size, camera=cam, labels=False)
        compared = 0
        for x, y in [(40, 30), (80, 60), (100, 50), (120, 90), (60, 80), (90, 40)]:
            e = inst.demo.explain((x, y), size, cam)
            if e.value is None or e.edge:
                continue
            compared += 1
            assert e.agrees(pixel_of(img, (x, y))), ((x, y), e.value, pixel_of(img, (x, y)))
        assert compared >= 4
    finally:
        inst.release()
