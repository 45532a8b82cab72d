"""The path_tracing demo: the numpy path tracer against exact answers, the GPU checks, and every
check seen to fail for a planted bias (a missing cos θ, a pdf off by 2)."""

from __future__ import annotations

import numpy as np
import pytest

import demos.path_tracing.checks as pt_checks
from demos.path_tracing import DEMO, Tracer, build_scene, cornell_box, furnace, render_reference, trace_reference
from demos.path_tracing.reference import DEFAULTS
from viewer.check_run import run_check
from viewer.rays import moller_trumbore
from viewer.render import instantiate, render_image

BY_NAME = {c.name: c for c in DEMO.checks}


@pytest.fixture(autouse=True)
def fresh_cpu_cache():
    pt_checks._cpu.cache_clear()
    yield
    pt_checks._cpu.cache_clear()


def test_cornell_geometry_is_the_published_box():
    s = cornell_box()
    c = s["corners"]
    assert len(c) == 32 and s["groups"].sum(axis=0)[1] == 32
    lo, hi = c.reshape(-1, 3).min(0), c.reshape(-1, 3).max(0)
    np.testing.assert_allclose(lo, [0, 0, 0])
    np.testing.assert_allclose(hi, [0.556, 0.5488, 0.5592])
    assert s["areas"].sum() == pytest.approx(0.130 * 0.105)  # the 130 x 105 mm light
    n = np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])
    assert (n[s["emitters"]][:, 1] < 0).all()  # the light faces down
    big = cornell_box(light_size=2.0)
    assert (big["emission"][3] * big["areas"].sum()) == pytest.approx(s["emission"][3] * s["areas"].sum())


def test_furnace_is_closed_and_faces_inward():
    s = furnace()
    c = s["corners"] - c_centre(s)
    n = np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])
    assert (np.sum(n * c.mean(axis=1), axis=1) < 0).all()
    edges = {}
    for tri in np.round(s["corners"], 9):
        for a, b in ((0, 1), (1, 2), (2, 0)):
            key = tuple(sorted((tuple(tri[a]), tuple(tri[b]))))
            edges[key] = edges.get(key, 0) + 1
    assert set(edges.values()) == {2}  # every edge shared by two triangles: closed


def c_centre(s):
    return s["corners"].reshape(-1, 3).mean(axis=0)


def test_matrix_moller_trumbore_matches_viewer_rays():
    tracer = Tracer(cornell_box())
    rng = np.random.default_rng(3)
    o = rng.uniform([0.05, 0.05, 0.05], [0.5, 0.5, 0.5], (500, 3))
    d = rng.normal(size=(500, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    t, tri = tracer.nearest(o, d)
    c = cornell_box()["corners"]
    tt, b1, b2, _ = moller_trumbore(o[:, None], d[:, None], c[None, :, 0], c[None, :, 1], c[None, :, 2])
    ok = (b1 >= 0) & (b2 >= 0) & (b1 + b2 <= 1) & (tt > 0)
    ref = np.where(ok, tt, np.inf).min(axis=1)
    assert (tri >= 0).mean() > 0.8  # the box is open only at the front
    np.testing.assert_allclose(t, ref, rtol=1e-12)
    assert np.array_equal(tri >= 0, np.isfinite(ref))


@pytest.mark.parametrize("estimator", ["plain", "nee", "mis"])
def test_cpu_furnace_is_one_and_truncation_is_biased(estimator):
    p = {"scene": "furnace", "estimator": estimator, "max_bounces": 2, "rr": False}
    img = render_reference(p, (4, 4), 64, 1)
    assert img.shape == (4, 4, 3) and img.dtype == np.float64
    assert img.mean() == pytest.approx(0.875, abs=0.02)  # 1 - 0.5^3
    if estimator == "plain":  # cosine sampling of a Lambert furnace has no variance at all
        np.testing.assert_allclose(img, 0.875, atol=1e-12)


def test_cpu_partition_sums_exactly_and_windows_select_lengths():
    p = {"max_bounces": 4}
    whole = trace_reference(p, (6, 6), 16, 4)
    np.testing.assert_allclose(whole["emitted"] + whole["direct"] + whole["indirect"], whole["image"], atol=1e-12)
    direct = trace_reference(p, (6, 6), 16, 4, window=(2, 2))
    np.testing.assert_allclose(direct["image"], whole["direct"], atol=1e-12)  # same seed, same paths
    assert whole["emitted"].max() > 1 and whole["indirect"].mean() > 0


def test_cpu_estimators_agree_in_mean():
    p = {"light_size": 2.5}
    imgs = {e: trace_reference({**p, "estimator": e}, (4, 4), 512, 10 + i)
            for i, e in enumerate(("plain", "nee", "mis"))}
    means = {e: r["image"].mean() for e, r in imgs.items()}
    se = {e: np.sqrt((r["var"] / r["n"]).sum()) / r["image"].size for e, r in imgs.items()}
    for e in ("plain", "nee"):
        assert abs(means[e] - means["mis"]) < 4 * np.hypot(se[e], se["mis"]), (means, se)


def test_defaults_match_the_schema():
    v = DEMO.schema.defaults()
    for k, value in DEFAULTS.items():
        assert v[k] == value, k
    assert build_scene(v)["corners"].shape == (32, 3, 3)


def test_headless_render_reaches_spp_in_one_call_and_restarts_on_change(ctx, shaders):
    inst = instantiate(ctx, DEMO, shaders, DEMO.schema.defaults().with_(spp=3, render_scale=1.0))
    try:
        render_image(ctx, inst.demo, (40, 24))
        acc = inst.demo.slots["image"]
        assert acc.count == 3 and acc.size == (40, 24)
        first = acc.read()["image"].copy()
        render_image(ctx, inst.demo, (40, 24))  # nothing changed: no more samples
        assert acc.count == 3
        np.testing.assert_array_equal(acc.read()["image"], first)
        inst.demo.values = inst.demo.values.with_(spp=5)  # more samples continue the estimate
        render_image(ctx, inst.demo, (40, 24))
        assert acc.count == 5
        inst.demo.values = inst.demo.values.with_(max_bounces=2)  # anything traced restarts it
        render_image(ctx, inst.demo, (40, 24))
        assert acc.count == 5 and not np.array_equal(acc.read()["image"], first)
    finally:
        inst.release()


def test_passes_do_not_change_the_estimate(ctx, shaders):
    """Sample k of a pixel has its own random stream: one pass of 4 or four passes of 1 give the same image."""
    from demos.path_tracing.views import SLOTS

    inst = instantiate(ctx, DEMO, shaders)
    try:
        demo = inst.demo
        v = demo.values.with_(spp=4)
        one = demo.gpu_estimate(v, (16, 12))["image"].copy()
        acc = demo.slots["image"]
        acc.reset(acc.size, "again")
        for _ in range(4):  # the window's way: bands of rows, one path per pixel per pass
            demo.estimate(v, demo.new_camera(), (16, 12), SLOTS["image"][0], progressive=True, budget=1.0)
        assert acc.count == 4
        np.testing.assert_allclose(acc.read()["image"], one, rtol=1e-4, atol=1e-5)
    finally:
        inst.release()


def test_linear_image_is_the_float_estimate(ctx, shaders):
    inst = instantiate(ctx, DEMO, shaders, DEMO.schema.defaults().with_(spp=2))
    try:
        img = inst.demo.linear_image((24, 16), DEMO.new_camera())
        assert img.shape == (16, 24, 3) and img.dtype == np.float32
        assert img.max() > 1.0  # the light: radiance, not a clipped colour
    finally:
        inst.release()


# --- the checks, and each seen to fail ---------------------------------------------------------------

def test_every_check_passes(ctx, shaders):
    for c in DEMO.checks:
        r = run_check(ctx, DEMO, c, shaders)
        assert r.passed and not r.error, (c.name, r.value, r.error)


def _run(ctx, lib, names, tmp_path=None):
    return {n: run_check(ctx, DEMO, BY_NAME[n], lib, artifacts=tmp_path) for n in names}


GPU_NEE_CHECKS = ("furnace_gpu_nee", "furnace_gpu_mis", "gpu_vs_cpu", "estimators_agree", "partition_sums",
                  "rmse_slope")


def test_missing_cos_theta_in_nee_fails_the_checks(ctx, broken_shaders, tmp_path):
    """Drop cos θ at the surface from next-event estimation: every check that sees NEE must fail (with
    PNGs); BSDF sampling alone (furnace_gpu_plain) is untouched and still passes."""
    lib = broken_shaders.edit("path_tracing/trace.frag", "* le_y * cos_s / light_pdf * w", "* le_y / light_pdf * w")
    results = _run(ctx, lib, (*GPU_NEE_CHECKS, "furnace_gpu_plain"), tmp_path / "art")
    for name in GPU_NEE_CHECKS:
        r = results[name]
        assert not r.passed and not r.error, (name, r.value, r.error)
        assert {p.name for p in r.artifacts} >= {"gpu.png", "diff.png"}
    assert results["furnace_gpu_plain"].passed


def test_lambert_pdf_off_by_two_fails_the_checks(ctx, broken_shaders):
    """A cosine-sampling pdf half its true value doubles every Lambert bounce's weight."""
    lib = broken_shaders.edit("path_tracing/material.glsl", "float p = (1.0 - ps) * max(dot(n, wi), 0.0) / PI;",
                              "float p = (1.0 - ps) * max(dot(n, wi), 0.0) / (2.0 * PI);")
    results = _run(ctx, lib, ("furnace_gpu_plain", "furnace_gpu_nee", "gpu_vs_cpu", "estimators_agree",
                              "partition_sums", "rmse_slope"))
    for name, r in results.items():
        assert not r.passed and not r.error, (name, r.value, r.error)


def test_light_pdf_off_by_two_fails_the_nee_checks(ctx, broken_shaders):
    lib = broken_shaders.edit("path_tracing/trace.frag", "float light_pdf = dist2 / (cos_l * u_emit_area);",
                              "float light_pdf = 2.0 * dist2 / (cos_l * u_emit_area);")
    for name, r in _run(ctx, lib, ("furnace_gpu_nee", "gpu_vs_cpu", "partition_sums")).items():
        assert not r.passed and not r.error, (name, r.value, r.error)


def test_cpu_checks_fail_for_a_planted_bias(ctx, shaders, monkeypatch):
    """The CPU side is held to the same: a BSDF pdf off by 2 fails the CPU furnace (and the GPU-vs-CPU
    check, whose reference it is); a light pdf off by 2 (the area doubled) fails the NEE furnace."""
    real_pdf = Tracer.brdf_pdf
    monkeypatch.setattr(Tracer, "brdf_pdf", lambda self, *a: 0.5 * real_pdf(self, *a))
    for name in ("furnace_cpu_plain", "gpu_vs_cpu"):
        r = run_check(ctx, DEMO, BY_NAME[name], shaders)
        assert not r.passed and not r.error, (name, r.value, r.error)
    monkeypatch.setattr(Tracer, "brdf_pdf", real_pdf)
    pt_checks._cpu.cache_clear()
    real_init = Tracer.__init__

    def doubled_area(self, scene):
        real_init(self, scene)
        self.area *= 2.0

    monkeypatch.setattr(Tracer, "__init__", doubled_area)
    r = run_check(ctx, DEMO, BY_NAME["furnace_cpu_nee"], shaders)
    assert not r.passed and not r.error, (r.value, r.error)
