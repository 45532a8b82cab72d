"""The sampling demo's CPU references, and its GPU checks seen to fail when the GLSL is wrong."""

from __future__ import annotations

import numpy as np
import pytest

from demos.sampling import (
    DEMO,
    convergence,
    density_histogram,
    halton,
    integrand,
    mc_estimate,
    pdf_hemisphere_cosine,
    pdf_hemisphere_uniform,
    radical_inverse,
    rotated_grid,
    sample_set,
    star_discrepancy,
    stratified,
    warp_disk_naive,
    warp_disk_uniform,
    warp_hemisphere_cosine,
    warp_hemisphere_uniform,
)
from viewer.check_run import run_check
from viewer.render import instantiate, render_image
from viewer.shaders import ShaderLibrary


def test_halton_is_the_radical_inverse():
    assert radical_inverse(np.array([1, 2, 3, 4, 5]), 2) == pytest.approx([0.5, 0.25, 0.75, 0.125, 0.625])
    np.testing.assert_allclose(halton(3), [[0.5, 1 / 3], [0.25, 2 / 3], [0.75, 1 / 9]])


def _brute_force_discrepancy(p: np.ndarray) -> float:
    best = 0.0
    for a in np.append(p[:, 0], 1.0):
        for b in np.append(p[:, 1], 1.0):
            closed = np.mean((p[:, 0] <= a) & (p[:, 1] <= b))
            open_ = np.mean((p[:, 0] < a) & (p[:, 1] < b))
            best = max(best, closed - a * b, a * b - open_)
    return best


@pytest.mark.parametrize("pattern", ["random", "stratified", "regular", "rotated", "halton"])
def test_star_discrepancy_is_exact(pattern):
    p = sample_set(pattern, 30, 3)
    d, (a, b) = star_discrepancy(p)
    assert d == pytest.approx(_brute_force_discrepancy(p), abs=1e-12)
    inside = np.mean((p[:, 0] <= a) & (p[:, 1] <= b)), np.mean((p[:, 0] < a) & (p[:, 1] < b))
    assert max(abs(inside[0] - a * b), abs(inside[1] - a * b)) == pytest.approx(d)  # the box attains it


def test_one_centred_point_has_discrepancy_three_quarters():
    assert star_discrepancy(np.array([[0.5, 0.5]]))[0] == pytest.approx(0.75)


def test_low_discrepancy_sets_beat_random():
    d = {k: star_discrepancy(sample_set(k, 256, 1))[0] for k in ("random", "stratified", "halton")}
    assert d["halton"] < d["stratified"] < d["random"]


def test_stratified_has_one_point_per_stratum():
    p = stratified(64, np.random.default_rng(0))
    cells = np.floor(p * 8).astype(int)
    assert len({tuple(c) for c in cells}) == 64


def test_rotated_grid_is_the_lectures_2x2_pattern():
    np.testing.assert_allclose(rotated_grid(4) * 8, [[3, 1], [7, 3], [1, 5], [5, 7]], atol=1e-12)
    p = rotated_grid(100)
    assert p.shape == (100, 2) and p.min() >= 0 and p.max() < 1


def test_disk_warps_follow_their_densities():
    xi = np.random.default_rng(1).random((200_000, 2))
    naive, right = warp_disk_naive(xi), warp_disk_uniform(xi)
    r_naive, r_right = np.hypot(naive[:, 0], naive[:, 1]), np.hypot(right[:, 0], right[:, 1])
    assert r_naive.max() <= 1 and r_right.max() <= 1
    assert np.mean(r_naive < 0.5) == pytest.approx(0.5, abs=0.005)    # P(r) = r
    assert np.mean(r_right < 0.5) == pytest.approx(0.25, abs=0.005)   # P(r) = r², area share
    h = density_histogram(right, 8)
    assert h.sum() == len(xi)
    assert density_histogram(np.array([[0.0, 0.95, 0.0]]), 8)[0].sum() == 1  # top row first


def test_hemisphere_warps_are_unit_and_cosine_distributed():
    xi = np.random.default_rng(2).random((100_000, 2))
    u, c = warp_hemisphere_uniform(xi), warp_hemisphere_cosine(xi)
    np.testing.assert_allclose(np.linalg.norm(u, axis=1), 1, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(c, axis=1), 1, atol=1e-12)
    assert np.mean(u[:, 2]) == pytest.approx(0.5, abs=0.005)      # z uniform
    assert np.mean(c[:, 2]) == pytest.approx(2 / 3, abs=0.005)    # density 2z


def test_mc_estimator_of_irradiance():
    xi = np.random.default_rng(3).random((50_000, 2))
    f, exact = integrand("cos_power", 1.0)
    assert exact == pytest.approx(np.pi)
    # cosine-weighted: f/p = π for every sample, zero variance
    assert mc_estimate(f, warp_hemisphere_cosine(xi), pdf_hemisphere_cosine) == pytest.approx(np.pi, rel=1e-12)
    assert mc_estimate(f, warp_hemisphere_uniform(xi), pdf_hemisphere_uniform) == pytest.approx(np.pi, rel=0.01)


def test_convergence_shows_variance_reduction_and_a_bad_p():
    good = convergence("cos_power", 2.0, 1, 16, log2_max=10)
    assert np.all(good["cosine"][4:] < good["uniform"][4:])
    bad = convergence("grazing", 1.0, 1, 16, log2_max=10)
    assert bad["cosine"][-1] > bad["uniform"][-1]


def test_default_frame_shows_all_panels(ctx, shaders):
    inst = instantiate(ctx, DEMO, shaders)
    try:
        img = render_image(ctx, inst.demo, (480, 270))
        info = inst.demo.info((480, 270))
        count = len(inst.gl)
        inst.demo.values = inst.demo.values.with_(seed=2, pattern="halton")  # warps, Halton, histograms again
        # the captures and read-backs release what they made (labels off: new words cache new textures)
        render_image(ctx, inst.demo, (480, 270), labels=False)
        assert len(inst.gl) == count
    finally:
        inst.release()
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 30
    assert info["N (used)"] == 128 and 0 < info["star discrepancy D*"] < 1
    bright = img.max(axis=2) > 150
    for rows in (slice(0, 135), slice(135, 270)):
        for cols in (slice(0, 240), slice(240, 480)):
            assert bright[rows, cols].sum() > 50  # something drawn in each of the four panels


def _break(root, old: str, new: str) -> ShaderLibrary:
    return root.edit("sampling/warps.glsl", old, new)


def test_checks_fail_when_the_naive_warp_is_fixed_by_mistake(ctx, broken_shaders, tmp_path):
    """r = ξ1 replaced by r = √ξ1: the warp, its histogram and the clumping teaching check fail."""
    lib = _break(broken_shaders, "float r = xi.x; ", "float r = sqrt(xi.x); ")
    by_name = {c.name: c for c in DEMO.checks}
    for name in ("warp_disk_naive", "histogram_disk_naive", "inner_ring_clumping"):
        r = run_check(ctx, DEMO, by_name[name], lib, artifacts=tmp_path / "art")
        assert not r.passed and not r.error, (name, r.value, r.error)
        assert {p.name for p in r.artifacts} == {"reference.png", "gpu.png", "diff.png"}
    assert run_check(ctx, DEMO, by_name["warp_disk_uniform"], lib).passed


def test_checks_fail_when_the_radical_inverse_is_wrong(ctx, broken_shaders):
    lib = _break(broken_shaders, "r += f * float(i % base);", "r += f * float((i + 1) % base);")
    r = run_check(ctx, DEMO, {c.name: c for c in DEMO.checks}["halton"], lib)
    assert not r.passed and r.value > 0.1


def test_checks_fail_when_the_cosine_pdf_is_wrong(ctx, broken_shaders):
    """p = 1/π instead of cos θ/π: the pdf check fails, and the estimator is biased so importance
    sampling no longer wins."""
    lib = _break(broken_shaders, "return vec4(r * cos(phi), r * sin(phi), z, z / PI);",
                 "return vec4(r * cos(phi), r * sin(phi), z, 1.0 / PI);")
    by_name = {c.name: c for c in DEMO.checks}
    for name in ("pdfs", "importance_sampling_wins"):
        r = run_check(ctx, DEMO, by_name[name], lib)
        assert not r.passed and not r.error, (name, r.value, r.error)


CHI2 = ("chi2_hemisphere_uniform", "chi2_hemisphere_cosine", "chi2_disk_uniform", "chi2_disk_naive")


def test_chi2_checks_pass_and_teach(ctx, shaders):
    """Issue 12: the four warps fit their pdfs at 10⁶ samples; the naive disk warp is rejected
    against the uniform disk (the declared outcome of ``chi2_disk_naive_is_not_uniform``)."""
    import time

    by_name = {c.name: c for c in DEMO.checks}
    for name in (*CHI2, "chi2_disk_naive_is_not_uniform"):
        t0 = time.perf_counter()
        r = run_check(ctx, DEMO, by_name[name], shaders)
        print(f"{name}: {r.metric} = {r.value:.4g} ({time.perf_counter() - t0:.2f} s)")
        assert r.passed and not r.error, (name, r.value, r.error)
    assert by_name["chi2_disk_naive_is_not_uniform"].metric.op == "<="


@pytest.mark.parametrize(("old", "new", "fails"), [
    # a slightly wrong inversion: z = ξ1^1.05 instead of ξ1 (still a unit vector)
    ("float s = sqrt(max(0.0, 1.0 - xi.x * xi.x));   // theta", "float zz = pow(xi.x, 1.05); "
     "float s = sqrt(max(0.0, 1.0 - zz * zz));   // theta", ()),
    # the cosine warp's height from the wrong power of 1 − ξ1 (r kept: no longer a unit vector)
    ("float z = sqrt(max(0.0, 1.0 - xi.x));", "float z = pow(max(0.0, 1.0 - xi.x), 0.55);",
     ("chi2_hemisphere_cosine",)),
    # the disk's radius r = ξ1^0.52 instead of √ξ1
    ("float r = sqrt(xi.x);                 // P(r) = r^2", "float r = pow(xi.x, 0.52);  // P(r) = r^2",
     ("chi2_disk_uniform",)),
    # the naive warp "fixed" by mistake: it fits the uniform disk, so the lesson's check fails
    ("float r = xi.x; ", "float r = sqrt(xi.x); ", ("chi2_disk_naive", "chi2_disk_naive_is_not_uniform")),
])
def test_chi2_checks_fail_for_a_broken_warp(ctx, broken_shaders, old, new, fails):
    lib = _break(broken_shaders, old, new)
    if old.startswith("float s"):  # the uniform hemisphere's z must follow its s
        lib = broken_shaders.edit("sampling/warps.glsl", "return vec4(cos(phi) * s, sin(phi) * s, xi.x, ",
                                  "return vec4(cos(phi) * s, sin(phi) * s, zz, ")
        fails = ("chi2_hemisphere_uniform",)
    by_name = {c.name: c for c in DEMO.checks}
    for name in (*CHI2, "chi2_disk_naive_is_not_uniform"):
        r = run_check(ctx, DEMO, by_name[name], lib)
        print(f"{new[:30]!r} {name}: {r.value:.4g} passed={r.passed}")
        assert not r.error, (name, r.error)
        assert r.passed == (name not in fails), (name, r.value)
