"""The reconstruction demo: kernels against independent implementations, pbrt's weighted average
against a brute-force loop, partition of unity, the ringing/blur figures, the (B, C) regions,
the hooks, and checks that fail when a shader is broken on purpose."""

from __future__ import annotations

import numpy as np
import pytest

from demos.reconstruction import (
    DEMO,
    bc_regions,
    box,
    edge_figures,
    gaussian,
    lanczos,
    mitchell,
    reconstruct,
    reconstruct_1d,
    sample_positions,
    scene,
    step_response,
    tent,
)
from demos.reconstruction import reference as ref
from viewer.check_run import run_check
from viewer.registry import Registry
from viewer.render import instantiate
from viewer.session import LiveDemo
from viewer.shaders import ShaderLibrary

X = np.linspace(-3.5, 3.5, 1401)
CHECKS = {c.name: c for c in DEMO.checks}


# --- kernels against independent implementations ----------------------------------------------
def test_gaussian_is_pbrt_v4s_truncated_density():
    from scipy.signal import windows
    from scipy.stats import norm

    for sigma, r in ((0.5, 1.5), (0.3, 1.0), (1.0, 2.5)):
        want = np.maximum(0.0, norm.pdf(X, scale=sigma) - norm.pdf(r, scale=sigma))
        assert np.abs(gaussian(X, sigma, r) - want).max() < 1e-12
        # scipy's window: exp(-n²/2std²) at integers n; on a grid of spacing h, std = σ / h
        h, m = 0.05, 121
        w = windows.gaussian(m, std=sigma / h) / np.sqrt(2 * np.pi * sigma ** 2)
        xs = (np.arange(m) - (m - 1) / 2) * h
        assert np.abs(gaussian(xs, sigma, r) - np.maximum(0.0, w - norm.pdf(r, scale=sigma))).max() < 1e-12
    assert gaussian(np.array([1.5, 1.6, -2.0]), 0.5, 1.5).tolist() == [0.0, 0.0, 0.0]  # continuous at r
    assert np.allclose(gaussian(X, 0.5), gaussian(X, 0.5, 1.5))  # radius defaults to 3σ


def _mitchell_from_the_table(x: np.ndarray, B: float, C: float) -> np.ndarray:
    """Mitchell & Netravali (1988), eq. 8: k(x) = P0 + P1|x| + P2|x|² + P3|x|³ on |x| < 1 and
    Q0 + Q1|x| + Q2|x|² + Q3|x|³ on 1 ≤ |x| < 2, with the coefficients of their table."""
    P = [(6 - 2 * B) / 6, 0.0, (-18 + 12 * B + 6 * C) / 6, (12 - 9 * B - 6 * C) / 6]
    Q = [(8 * B + 24 * C) / 6, (-12 * B - 48 * C) / 6, (6 * B + 30 * C) / 6, (-B - 6 * C) / 6]
    t = np.abs(x)
    out = np.zeros_like(t)
    for k in range(4):
        out += np.where(t < 1, P[k] * t ** k, np.where(t < 2, Q[k] * t ** k, 0.0))
    return out


@pytest.mark.parametrize(("B", "C"), [(1 / 3, 1 / 3), (0.0, 0.5), (1.0, 0.0), (0.2, 0.9), (0.0, 0.0)])
def test_mitchell_equals_the_papers_coefficient_table(B, C):
    assert np.abs(mitchell(X, B, C) - _mitchell_from_the_table(X, B, C)).max() < 1e-13


def test_mitchell_special_cases_are_the_b_spline_and_catmull_rom():
    from scipy.interpolate import BSpline

    spline = BSpline.basis_element([-2, -1, 0, 1, 2], extrapolate=False)
    xs = np.linspace(-1.999, 1.999, 999)
    assert np.abs(mitchell(xs, 1.0, 0.0) - spline(xs)).max() < 1e-12
    t = np.abs(xs)  # Keys' cubic convolution with a = -1/2 is Catmull-Rom
    keys = np.where(t < 1, 1.5 * t ** 3 - 2.5 * t ** 2 + 1, -0.5 * t ** 3 + 2.5 * t ** 2 - 4 * t + 2)
    assert np.abs(mitchell(xs, 0.0, 0.5) - keys).max() < 1e-12


@pytest.mark.parametrize("a", [1, 2, 3])
def test_lanczos_is_the_windowed_sinc(a):
    x = X[np.abs(X) > 1e-9]
    by_hand = np.where(np.abs(x) < a, a * np.sin(np.pi * x) * np.sin(np.pi * x / a) / (np.pi ** 2 * x ** 2), 0.0)
    assert np.abs(lanczos(x, a) - by_hand).max() < 1e-12
    assert np.abs(lanczos(x, a) - np.where(np.abs(x) < a, np.sinc(x) * np.sinc(x / a), 0)).max() < 1e-15
    assert lanczos(np.array([0.0]), a)[0] == 1.0


def test_box_and_tent_on_a_grid_are_nearest_and_linear_interpolation():
    xi = np.arange(12) + 0.5
    L = np.random.default_rng(0).random(12)
    xs = np.linspace(0.51, 11.49, 300)
    assert np.allclose(reconstruct_1d(L, xi, tent, xs), np.interp(xs, xi, L), atol=1e-14)
    nearest = L[np.clip(np.floor(xs).astype(int), 0, 11)]
    off_ties = np.abs(xs - np.round(xs)) > 1e-9
    assert np.array_equal(reconstruct_1d(L, xi, box, xs)[off_ties], nearest[off_ties])


# --- the weighted average ------------------------------------------------------------------------
def test_reconstruct_equals_a_brute_force_loop():
    rng = np.random.default_rng(4)
    n = 6
    pos = sample_positions(n, jittered=True, seed=2)
    L = rng.random((n * n, 3))
    for name in ref.FILTER_NAMES:
        f, r = ref.make_filter(name, sigma=0.45, g_radius=1.2, B=0.1, C=0.6, a=3)
        img, wsum = reconstruct(L, pos, f, r, (15, 12), (n, n), return_weights=True)
        for py in range(12):
            for px in range(15):
                q = np.array([(px + 0.5) * n / 15, (py + 0.5) * n / 12])
                w = f(q[0] - pos[:, 0]) * f(q[1] - pos[:, 1])
                assert abs(wsum[py, px] - w.sum()) < 1e-12
                want = (w[:, None] * L).sum(0) / w.sum() if w.sum() != 0 else np.zeros(3)
                assert np.allclose(img[py, px], want, rtol=1e-9, atol=1e-12), (name, px, py)


def test_reconstruct_is_separable_on_a_grid():
    """On a regular grid a separable filter's 2D average of L(x) L(y) is the product of 1D averages."""
    n = 8
    pos = sample_positions(n, jittered=False)
    lx, ly = np.cos(pos[:, 0]), np.sin(pos[:, 1])
    f, r = ref.make_filter("lanczos", a=2)
    img = reconstruct(lx * ly, pos, f, r, (32, 32), (n, n))[..., 0]
    c = (np.arange(32) + 0.5) * n / 32
    ax = reconstruct_1d(np.cos(np.arange(n) + 0.5), np.arange(n) + 0.5, f, c)
    ay = reconstruct_1d(np.sin(np.arange(n) + 0.5), np.arange(n) + 0.5, f, c)
    assert np.abs(img - np.outer(ay, ax)).max() < 1e-12


# --- partition of unity --------------------------------------------------------------------------
def test_mitchell_sums_to_one_everywhere_and_its_first_moment_vanishes_only_on_the_line():
    x = np.linspace(0.0, 1.0, 101)[:, None]
    i = np.arange(-4, 6)[None, :]
    for B, C in np.random.default_rng(1).random((20, 2)):
        k = mitchell(x - i, B, C)
        assert np.abs(k.sum(1) - 1).max() < 1e-13
        moment = (k * (i - x)).sum(1)  # closed form: (B + 2C − 1) x (1 − x)(1 − 2x), at most |B + 2C − 1| / (6√3)
        t = x[:, 0]
        assert np.abs(moment - (B + 2 * C - 1) * t * (1 - t) * (1 - 2 * t)).max() < 1e-13
        c_on = C / 2  # on the line: B = 1 - 2C, with C in [0, 1/2]
        on = mitchell(x - i, 1 - 2 * c_on, c_on)
        assert np.abs((on * (i - x)).sum(1)).max() < 1e-13


def test_the_unity_checks_fail_off_the_line(ctx, shaders):
    """The CPU and GPU partition-of-unity checks are not vacuous: with B + 2C = 0.6 both fail."""
    for name in ("unity_cpu", "unity_gpu"):
        check = CHECKS[name]
        bent = type(check)(**{**check.__dict__, "params": {**check.params, "B": 0.2, "C": 0.2}})
        r = run_check(ctx, DEMO, bent, shaders)
        assert not r.error and not r.passed and r.value > 1e-4, (name, r.value)


# --- ringing and blur ------------------------------------------------------------------------------
def test_step_figures_of_the_lecture_filters():
    xs = np.linspace(-3, 3, 6001)
    fig = {n: edge_figures(step_response(ref.make_filter(n)[0], xs), xs) for n in ref.FILTER_NAMES}
    for n in ("box", "tent", "gaussian"):  # no negative lobe: never outside [0, 1]
        assert fig[n][0] == 0 and fig[n][1] == 0
    assert fig["mitchell"][0] == pytest.approx(0.0363, abs=2e-4)
    assert fig["lanczos"][0] > fig["mitchell"][0]  # larger lobes, more ringing ...
    assert fig["gaussian"][2] > fig["mitchell"][2] > fig["lanczos"][2]  # ... and less blur
    assert fig["tent"][2] == pytest.approx(0.8, abs=1e-3)  # linear ramp between the samples at ±½


def test_the_image_figures_are_the_1d_step_response_at_the_pixels():
    v = DEMO.schema.defaults().with_(filter="mitchell", row1="edge", factor="4")
    from demos.reconstruction.checks import figures_of

    img = ref.reconstruct_content(v, "edge")
    n = ref.OUT // 4
    xs = (np.arange(ref.OUT // 2) + 0.5) * n / ref.OUT
    edge = ref.SQUARE[0] * n
    one_d = edge_figures(step_response(ref.make_filter("mitchell")[0], xs - edge), xs)
    assert np.abs(figures_of(img, v) - one_d).max() < 1e-12


def test_bc_regions_put_the_named_filters_where_the_paper_has_them():
    lab = bc_regions()
    cells = lab.shape[0]

    def at(b, c):
        return ref.REGIONS[lab[min(int((1 - c) * cells), cells - 1), min(int(b * cells), cells - 1)]]

    assert at(1 / 3, 1 / 3) == "satisfactory"
    assert at(1.0, 0.0) == "blurring"   # the B-spline
    assert at(0.05, 0.6) == "ringing"
    assert at(0.95, 0.95) == "anisotropy" and at(0.02, 0.02) == "anisotropy"


# --- hooks ---------------------------------------------------------------------------------------
def test_the_holes_check_has_holes():
    v = DEMO.schema.defaults().with_(**{k: x for k, x in CHECKS["image_holes"].params.items()})
    _, wsum = ref.reconstruct_content(v, v.row1, return_weights=True)
    assert 0.05 < (wsum == 0).mean() < 0.5


def test_a_click_in_the_bc_plane_returns_b_and_c(ctx, shaders):
    inst = instantiate(ctx, DEMO, shaders)
    try:
        demo, size = inst.demo, (1280, 720)
        p = scene.panel("all", size, "bc")
        bx, by, bw, bh = p.body
        out = demo.mouse_press(bx + 0.25 * bw, by + 0.4 * bh, 0, size)
        assert out == pytest.approx({"B": 0.25, "C": 0.6})
        assert demo.mouse_drag(bx - 50, by - 50, 0, size) == {"B": 0.0, "C": 1.0}  # dragged out: clamped
        assert demo.mouse_release(bx, by, 0, size) == {}
        assert demo.mouse_press(5, 5, 0, size) is None  # the plot: not mine
        assert demo.mouse_drag(bx + 1, by + 1, 0, size) is None
        assert scene.panel("images", size, "bc") is None
    finally:
        inst.release()


def test_clicks_go_through_the_session(ctx, shaders):
    live = LiveDemo(ctx, Registry(), shaders)
    try:
        assert live.load("reconstruction")
        p = scene.panel("bc_plane", (900, 600), "bc")
        live.set_values({"view": "bc_plane"})
        bx, by, bw, bh = p.body
        assert live.input("mouse_press", bx + bw / 2, by + bh - 1, 0, (900, 600))
        assert live.values.B == pytest.approx(0.5) and live.values.C == pytest.approx(1 / bh)
        assert live.input("mouse_release", bx, by, 0, (900, 600))
    finally:
        live.close()


def test_info_gives_the_selected_filters_figures(ctx, shaders):
    inst = instantiate(ctx, DEMO, shaders)
    try:
        info = inst.demo.info((640, 360))
        assert info["mitchell"]["overshoot"] == pytest.approx(0.0363, abs=2e-4)
        assert info["gaussian"]["overshoot"] == 0 and info["B + 2C"] == pytest.approx(1.0)
    finally:
        inst.release()


# --- shaders broken on purpose ----------------------------------------------------------------------
BREAKAGES = [
    ("filters.glsl", "(-12.0 * B - 48.0 * C) * t", "(-12.0 * B - 47.0 * C) * t",
     ("kernels_glsl", "step_responses_glsl", "image_grid", "edge_figures_mitchell", "unity_gpu")),
    ("filters.glsl", "return abs(x) < a ? sinc(x) * sinc(x / a) : 0.0;", "return abs(x) < a ? sinc(x) : 0.0;",
     ("kernels_glsl", "step_responses_glsl", "image_jittered_sums", "edge_figures_lanczos")),
    ("filters.glsl", "gauss_density(x, sigma) - gauss_density(radius, sigma)", "gauss_density(x, sigma)",
     ("kernels_glsl", "edge_figures_gaussian")),
    ("recon.frag", "ivec2 hi = min(ivec2(floor(q + r)), ivec2(u_n - 1));",
     "ivec2 hi = min(ivec2(floor(q + r)) - 1, ivec2(u_n - 1));", ("image_grid", "unity_gpu", "image_jittered_sums")),
    ("show.frag", "if (lo < 0.0) c", "if (lo < -0.02) c", ("shown_out_of_range", "shown_out_of_range_edge")),
    ("show.frag", "if (hi > 1.0) c", "if (hi >= 1.0) c", ("shown_out_of_range_edge",)),
    ("show.frag", "float lo = min(v.r, min(v.g, v.b));", "float lo = max(v.r, min(v.g, v.b));",
     ("shown_out_of_range",)),
    ("show.frag", "clamp(v, 0.0, 1.0)", "clamp(v, 0.0, 0.98)", ("shown_clamped",)),
    ("recon.frag", "den != 0.0 ? num / den", "den != 0.1 ? num / den", ("image_holes",)),
    ("show.frag", "if (t.a == 0.0) c = vec3(1.0, 0.0, 1.0);", "if (t.a == 0.0) c = vec3(1.0, 0.0, 0.5);",
     ("shown_holes",)),
    ("curve.vert", "y = filter1d(u_kind, x, u_params, u_a);", "y = filter1d(u_kind, x * 1.01, u_params, u_a);",
     ("kernels_glsl",)),
]


@pytest.mark.parametrize(("path", "old", "new", "failing"), BREAKAGES, ids=[f"{b[0]}:{b[3][0]}" for b in BREAKAGES])
def test_a_broken_shader_fails_its_checks(ctx, broken_shaders, tmp_path, path, old, new, failing):
    lib: ShaderLibrary = broken_shaders.edit(f"reconstruction/{path}", old, new)
    for name in failing:
        r = run_check(ctx, DEMO, CHECKS[name], lib, artifacts=tmp_path / "art")
        assert not r.error, (name, r.error)
        assert not r.passed, (name, r.value)
        assert {p.name for p in r.artifacts} >= {"reference.png", "gpu.png"}


def test_no_labels_leaves_out_exactly_the_words(ctx, shaders):
    from demos.reconstruction.frame import overlay_alpha
    from viewer.render import render_image

    inst = instantiate(ctx, Registry().load("reconstruction"), shaders)
    try:
        size = (800, 500)
        words = render_image(ctx, inst.demo, size, labels=True).astype(int)
        bare = render_image(ctx, inst.demo, size, labels=False).astype(int)
        changed = np.abs(words - bare).max(axis=-1) > 0
        covered = overlay_alpha(inst.demo.values, size)
        assert changed.sum() > 500, "the words are drawn with labels on"
        assert not (changed & ~covered).any(), "--no-labels changes nothing but the words"
    finally:
        inst.release()
