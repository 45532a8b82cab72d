"""The photon-mapping demo: its k-d tree against brute force and scipy, the CPU photon tracer, the
exact irradiance, and every declared check seen to fail for a planted bug."""

from __future__ import annotations

import numpy as np
import pytest

from demos.photon_mapping import (
    DEMO,
    brute_force_knn,
    build_kdtree,
    emitted_power,
    knn,
    photon_map,
    radiance_estimate,
    rectangle_irradiance,
    scene,
    trace_photons,
)
from demos.photon_mapping import kdtree as kd
from demos.photon_mapping import reference as ref
from viewer.check_run import run_check
from viewer.render import instantiate, render_image

CHECKS = {c.name: c for c in DEMO.checks}


def _wall_points(n: int, seed: int) -> np.ndarray:
    """Points on the five walls of the box (the shape of a photon map: flat, axis-aligned)."""
    rng = np.random.default_rng(seed)
    face = rng.integers(0, 5, n)
    p = rng.uniform(-1, 1, (n, 3))
    axis = np.array([1, 1, 2, 0, 0])[face]
    p[np.arange(n), axis] = np.array([-1.0, 1.0, -1.0, -1.0, 1.0])[face]
    return p


@pytest.mark.parametrize(("kind", "k"), [("walls", 1), ("walls", 30), ("cube", 12), ("duplicates", 7)])
def test_knn_equals_brute_force_and_scipy(kind, k):
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(3)
    pts = _wall_points(6000, 1) if kind == "walls" else rng.random((6000, 3))
    if kind == "duplicates":  # exact ties: the same point twice, ties broken by index on both sides
        pts = np.vstack([pts, pts[:2000]])
    queries = np.vstack([_wall_points(300, 2), rng.uniform(-1, 1, (200, 3)), pts[:50]])
    tree = build_kdtree(pts, leaf_size=5)
    idx, dist = knn(tree, queries, k)
    bi, bd = brute_force_knn(pts, queries, k)
    assert np.array_equal(idx, bi) and np.array_equal(dist, bd)
    sd, si = cKDTree(pts).query(queries, k)
    np.testing.assert_allclose(dist, np.asarray(sd).reshape(dist.shape), rtol=0, atol=1e-12)
    if kind != "duplicates":  # scipy breaks exact ties its own way
        assert np.array_equal(idx, np.asarray(si).reshape(idx.shape))


def test_tree_is_built_by_coordinate_cycling_median_splits():
    pts = np.random.default_rng(0).random((4000, 3))
    tree = build_kdtree(pts, leaf_size=8)
    assert tree.axis[0] == 0 and tree.axis[tree.left[0]] == tree.axis[tree.right[0]] == 1
    assert tree.depth == int(np.ceil(np.log2(4000 / 8))) + 1
    inner = np.flatnonzero(tree.axis >= 0)
    for node in inner:
        ax, s = tree.axis[node], tree.split[node]
        left = pts[tree.order[tree.lo[tree.left[node]]:tree.hi[tree.left[node]]], ax]
        right = pts[tree.order[tree.lo[tree.right[node]]:tree.hi[tree.right[node]]], ax]
        assert left.max() <= s <= right.min()
        assert abs(len(left) - len(right)) <= 1  # the median
    # a wall's photons have no extent across it: that axis is skipped in the cycle
    flat = build_kdtree(np.c_[pts[:, 0], np.full(4000, -1.0), pts[:, 2]])
    assert 1 not in set(flat.axis[flat.axis >= 0].tolist())


def test_knn_without_the_far_side_misses_neighbours(monkeypatch):
    pts = _wall_points(5000, 4)
    q = _wall_points(400, 5)
    monkeypatch.setattr(kd, "far_side_needed", lambda cell, bound: np.zeros(len(cell), dtype=bool))
    idx, _ = knn(build_kdtree(pts), q, 20)
    assert not np.array_equal(idx, brute_force_knn(pts, q, 20)[0])


def test_photons_carry_the_lights_power_and_keep_it_at_white_walls():
    recs = trace_photons(4096, 2, 25.0)
    np.testing.assert_allclose(emitted_power(recs), [25.0] * 3, rtol=1e-12)
    kinds = np.rint(recs[:, :, 3])
    # first hits keep Φ/N; after white surfaces only (roulette with P = max ρ = ρ) the power is unchanged
    direct = recs[kinds == ref.DIRECT]
    np.testing.assert_allclose(direct[:, 4:7], 25.0 / 4096)
    _, power, surf = photon_map(recs, (ref.GLOBAL,))
    assert (power <= 25.0 / 4096 * (1 + 1e-12)).all() and len(surf) > 0
    assert set(np.unique(kinds).tolist()) == {-1, 0, 1, 2, 3, 4}


def test_rectangle_irradiance_matches_monte_carlo():
    rng = np.random.default_rng(1)
    x = np.array([[0.3, -1.0, 0.2], [-0.7, -1.0, 0.6]])
    n = np.array([[0.0, 1.0, 0.0]] * 2)
    m = 400000
    lx, lz = scene.LIGHT_CENTRE
    y = np.c_[lx + rng.uniform(-1, 1, m) * scene.LIGHT_HALF, np.ones(m), lz + rng.uniform(-1, 1, m) * scene.LIGHT_HALF]
    for p, e in zip(x, rectangle_irradiance(x, n, 2.0), strict=True):
        d = y - p
        r2 = (d * d).sum(1)
        mc = 2.0 * scene.LIGHT_AREA * np.mean(d[:, 1] ** 2 / r2 ** 2)  # cos θ_x = cos θ_y = Δy / r
        assert e == pytest.approx(mc, rel=3e-3)


def test_bias_of_the_disc_average_grows_as_r_squared():
    """The estimate averages L over the disc ΔA = π r²: under the light (a maximum of L) that average
    falls short of L by ≈ (r²/8) |∇²L|, so halving r quarters the bias."""
    x = np.array([[scene.LIGHT_CENTRE[0], -1.0, scene.LIGHT_CENTRE[1]]])
    up = np.array([[0.0, 1.0, 0.0]])
    exact = rectangle_irradiance(x, up, 1.0)[0]

    def disc_mean(r: float) -> float:
        rho, th = np.meshgrid(np.sqrt((np.arange(200) + 0.5) / 200) * r, np.linspace(0, 2 * np.pi, 64, endpoint=False))
        p = np.c_[x[0, 0] + (rho * np.cos(th)).ravel(), np.full(rho.size, -1.0), x[0, 2] + (rho * np.sin(th)).ravel()]
        return float(rectangle_irradiance(p, np.tile(up, (len(p), 1)), 1.0).mean())

    biases = [exact - disc_mean(r) for r in (0.2, 0.1, 0.05)]
    assert all(b > 0 for b in biases)
    assert biases[0] / biases[1] == pytest.approx(4.0, rel=0.08)
    assert biases[1] / biases[2] == pytest.approx(4.0, rel=0.03)


def test_estimate_is_exact_for_uniform_photons_on_a_plane():
    rng = np.random.default_rng(0)
    m = 40000
    pos = np.c_[rng.uniform(-1, 1, m), np.full(m, -1.0), rng.uniform(-1, 1, m)]
    power = np.full((m, 3), 2.0 / m)  # 2 W over 4 m²: E = 0.5 W/m², L = ρ E / π
    q = np.c_[rng.uniform(-0.5, 0.5, (50, 1)), np.full(50, -1.0), rng.uniform(-0.5, 0.5, (50, 1))]
    est, r = radiance_estimate(build_kdtree(pos), power, q, np.full((50, 3), 0.6), 400)
    assert est.mean() == pytest.approx(0.6 * 0.5 / np.pi, rel=0.05) and (r > 0).all()


def test_declared_checks_pass(ctx, shaders):
    for check in DEMO.checks:
        r = run_check(ctx, DEMO, check, shaders)
        assert r.passed and not r.error, (r.check, r.value, r.error)


def test_power_not_divided_by_the_count_fails_three_checks(ctx, broken_shaders, tmp_path):
    lib = broken_shaders.edit("photon_mapping/photons.vert", "vec3(u_power / float(u_count))", "vec3(u_power)")
    for name in ("photon_power", "estimate_matches_exact", "estimate_error_falls"):
        r = run_check(ctx, DEMO, CHECKS[name], lib, artifacts=tmp_path)
        assert not r.passed and not r.error, (name, r.value, r.error)


def test_a_wrong_refraction_fails_the_gpu_cpu_photon_check(ctx, broken_shaders):
    lib = broken_shaders.edit("photon_mapping/scene.glsl", "float eta = entering ? 1.0 / IOR : IOR;",
                              "float eta = entering ? IOR : 1.0 / IOR;")
    r = run_check(ctx, DEMO, CHECKS["photons_gpu_cpu_glass"], lib)
    assert not r.passed and not r.error and r.value > 0.01
    assert run_check(ctx, DEMO, CHECKS["photons_gpu_cpu_mirror"], lib).passed  # the mirror does not refract


def test_a_wrong_brdf_in_the_path_tracer_fails_the_mean_check(ctx, broken_shaders):
    lib = broken_shaders.edit("photon_mapping/pathtrace.frag", "return blocked ? vec3(0.0) : rho / PI *",
                              "return blocked ? vec3(0.0) : rho *")
    r = run_check(ctx, DEMO, CHECKS["estimate_mean_equals_path_tracer"], lib)
    assert not r.passed and not r.error and r.value > 0.5


def test_a_tree_that_skips_the_far_side_fails_the_knn_check(ctx, shaders, monkeypatch):
    monkeypatch.setattr(kd, "far_side_needed", lambda cell, bound: np.zeros(len(cell), dtype=bool))
    r = run_check(ctx, DEMO, CHECKS["kdtree_equals_brute_force"], shaders)
    assert not r.passed and not r.error and r.value < 0.99


def test_a_wrong_disc_area_fails_the_estimate_checks(ctx, shaders, monkeypatch):
    real = ref.radiance_estimate

    def wrong(tree, power, points, rho, n):  # ΔA = π r instead of π r²
        est, r = real(tree, power, points, rho, n)
        return est * r[:, None], r

    monkeypatch.setattr(ref, "radiance_estimate", wrong)
    for name in ("estimate_matches_exact", "estimate_mean_equals_path_tracer"):
        r = run_check(ctx, DEMO, CHECKS[name], shaders)
        assert not r.passed and not r.error, (name, r.value)


def test_every_view_renders_with_its_words(ctx, shaders):
    inst = instantiate(ctx, DEMO, shaders)
    try:
        for view in ("grid", "photons", "estimate", "radius", "reference"):
            inst.demo.values = inst.demo.values.with_(view=view, photons_log2=10, paths=5)
            inst.demo.changed({"view"})
            img = render_image(ctx, inst.demo, (320, 180))
            assert img.std() > 5, view
            bare = render_image(ctx, inst.demo, (320, 180), labels=False)
            assert (img != bare).any(), f"{view}: no title drawn"
        lin = inst.demo.linear_image((40, 30), DEMO.new_camera())
        assert lin.shape == (30, 40, 3) and lin.dtype == np.float32 and np.isfinite(lin).all()
    finally:
        inst.release()
