"""Metropolis–Hastings in the sampling demo: the numpy reference, the GLSL chains against it and
against the target (χ²), the broken proposal rejected, planted bugs seen to fail, and the
explained pixels of every view against the GPU's frame."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from demos.sampling import DEMO
from demos.sampling import layout as geo
from demos.sampling.explain import dot_size, sample_xi, to_pixels
from demos.sampling.metropolis import (
    BUMPS_1D,
    BUMPS_2D,
    bin_probabilities_1d,
    bin_probabilities_2d,
    expected_1d,
    hastings_factor,
    histogram_1d,
    metropolis,
    one_step,
    random_uniform,
    target_density,
)
from demos.sampling.reference import WARPS
from viewer.check_run import run_check
from viewer.explain import pixel_of
from viewer.params import ParamError
from viewer.render import instantiate, render_image
from viewer.stats import chi2_from_counts

MH = [c.name for c in DEMO.checks if c.name.startswith("metropolis_")]


def test_random_numbers_are_uniform_and_independent_of_the_chain():
    u = random_uniform(3, np.arange(100000, dtype=np.uint32), 7, 2)
    assert 0 <= u.min() and u.max() < 1
    counts = np.bincount((u * 16).astype(int), minlength=16)
    assert chi2_from_counts(counts, np.full(16, 100000 / 16)).p_value > 0.001
    assert abs(np.corrcoef(u, random_uniform(3, np.arange(100000, dtype=np.uint32), 7, 1))[0, 1]) < 0.02


def test_hastings_factor_is_the_ratio_of_the_gaussian_proposals():
    rng = np.random.default_rng(0)
    x, x_new = rng.normal(size=(5, 2)), rng.normal(size=(5, 2))
    delta, sigma = np.array([[0.4, 0.0]] * 5), np.full(5, 0.7)

    def t(a, b):  # T(a → b) = N(b; a + δ, σ² I)
        return np.exp(-((b - a - delta) ** 2).sum(1) / (2 * sigma ** 2))

    np.testing.assert_allclose(np.exp(hastings_factor(x, x_new, delta, sigma)), t(x_new, x) / t(x, x_new))


def test_bin_probabilities_integrate_the_normalised_target():
    edges = np.linspace(-5, 5, 11)
    x = np.linspace(-5, 5, 200001)
    f = target_density(x[:, None], BUMPS_1D)
    numeric = [np.trapezoid(f[(x >= a) & (x <= b)], x[(x >= a) & (x <= b)]) for a, b in itertools.pairwise(edges)]
    np.testing.assert_allclose(bin_probabilities_1d(edges, BUMPS_1D), numeric, atol=1e-6)
    assert bin_probabilities_1d(np.array([-np.inf, np.inf]), BUMPS_1D)[0] == pytest.approx(1.0)
    assert bin_probabilities_2d(np.linspace(-12, 12, 9), BUMPS_2D).sum() == pytest.approx(1.0)


def test_cpu_chains_fit_the_target_and_the_broken_proposal_does_not():
    n = 4000
    for kind, fits in (("symmetric", True), ("hastings", True), ("no_hastings", False)):
        last, acc = metropolis(BUMPS_1D, 1, np.full(n, 1.5), 96, kind, 0.5, 5, 3.0, record=False)
        r = chi2_from_counts(histogram_1d(last[0, :, 0], 40)[0], expected_1d(BUMPS_1D, 40, n))
        assert (r.p_value > 0.001) == fits, (kind, r.p_value)
        assert 0.3 < acc.mean() / 96 < 0.8


def test_the_recorded_chain_follows_the_lectures_loop():
    states, acc = metropolis(BUMPS_2D, 2, np.array([0.8, 30.0]), 50, "symmetric", 0.0, 2, 1.0)
    assert states.shape == (51, 2, 2) and np.all(states[0] == 1.0)
    moved = np.any(states[1:] != states[:-1], axis=-1).sum(axis=0)
    assert moved.tolist() == acc.tolist() and acc[0] > acc[1]  # wide steps are refused more often


@pytest.mark.parametrize("kind", ["symmetric", "hastings", "no_hastings"])
def test_one_step_explains_the_recorded_chain(kind):
    states, _ = metropolis(BUMPS_1D, 1, np.array([1.5, 0.4]), 40, kind, 0.5, 9, 3.0)
    for chain, sigma in ((0, 1.5), (1, 0.4)):
        for i in range(1, 41):
            n = one_step(BUMPS_1D, states[i - 1, chain], sigma, kind, 0.5, 9, chain, i)
            expected = n["X'"] if n["accepted"] else states[i - 1, chain]
            np.testing.assert_allclose(states[i, chain], expected)


def test_validate_refuses_bad_bumps_and_burn_in():
    v = DEMO.schema.defaults()
    for bad in ({"bumps_1d": [[0.0, 0.0, 1.0]]}, {"bumps_1d": [[0.0, 1.0, 0.0]]},
                {"bumps_2d": [[0.0, 0.0, 1.0, -1.0]]}, {"burn_in": 1000, "chain_steps": 1000}):
        with pytest.raises(ParamError):
            DEMO.validate(v.with_(**bad))
    DEMO.validate(v)


def test_metropolis_checks_pass(ctx, shaders):
    by_name = {c.name: c for c in DEMO.checks}
    for name in MH:
        r = run_check(ctx, DEMO, by_name[name], shaders)
        print(f"{name}: {r.metric} = {r.value:.4g} ({r.seconds:.2f} s)")
        assert r.passed and not r.error, (name, r.value, r.error)


@pytest.mark.parametrize(("old", "new", "fails"), [
    # a biased acceptance: min(1, 1.1 a)
    ("float a = exp(min(log_a, 0.0));", "float a = min(1.0, 1.1 * exp(min(log_a, 0.0)));",
     {"metropolis_chi2_1d_symmetric", "metropolis_chi2_1d_hastings", "metropolis_chi2_2d_symmetric",
      "metropolis_chi2_2d_hastings", "metropolis_chains_1d_gpu_equal_cpu", "metropolis_chains_2d_gpu_equal_cpu",
      "metropolis_2d_views"}),  # the displayed histogram comes from the same biased chains
    # the Hastings ratio's exponent with the wrong sign
    ("log_a += -2.0 *", "log_a += 2.0 *",
     {"metropolis_chi2_1d_hastings", "metropolis_chi2_2d_hastings", "metropolis_chains_1d_gpu_equal_cpu",
      "metropolis_chains_2d_gpu_equal_cpu"}),
    # the ratio "fixed" into the broken proposal: the lesson's checks fail
    ("if (u_kind == 1) log_a", "if (u_kind >= 1) log_a",
     {"metropolis_no_hastings_is_rejected_1d", "metropolis_no_hastings_is_rejected_2d",
      "metropolis_chains_1d_gpu_equal_cpu", "metropolis_chains_2d_gpu_equal_cpu"}),
])
def test_metropolis_checks_fail_for_a_planted_bug(ctx, broken_shaders, old, new, fails):
    lib = broken_shaders.edit("sampling/metropolis.vert", old, new)
    by_name = {c.name: c for c in DEMO.checks}
    for name in MH:
        r = run_check(ctx, DEMO, by_name[name], lib)
        assert not r.error, (name, r.error)
        assert r.passed == (name not in fails), (name, r.value)


def _compare(ctx, shaders, values, size, pixels):
    inst = instantiate(ctx, DEMO, shaders, values)
    try:
        img = render_image(ctx, inst.demo, size, labels=False)
        n_gl = len(inst.gl)
        compared, bad = 0, []
        for x, y in pixels:
            e = inst.demo.explain((int(x), int(y)), size, None)
            assert e.steps
            if e.value is None or e.edge:
                continue
            compared += 1
            if not e.agrees(pixel_of(img, (x, y))):
                bad.append(((x, y), e.steps[-1].label, np.round(e.value, 3), pixel_of(img, (x, y))))
        inst.demo.values = inst.demo.values.with_(seed=values.seed + 1)
        render_image(ctx, inst.demo, size, labels=False)
        assert len(inst.gl) == n_gl  # chains and captures release what they made
        return compared, bad
    finally:
        inst.release()


def test_explained_metropolis_pixels_equal_the_gpu(ctx, shaders):
    size = (960, 600)
    grid = [(x, y) for y in np.linspace(8, 591, 22).astype(int) for x in np.linspace(8, 951, 30).astype(int)]
    for extra in ({}, {"proposal": "no_hastings", "start": -4.0, "burn_in": 300}):
        values = DEMO.schema.defaults().with_(panel="metropolis", **extra)
        compared, bad = _compare(ctx, shaders, values, size, grid)
        assert compared >= 150 and not bad, (compared, bad[:4])


@pytest.mark.parametrize("panel", ["points", "disk", "hemisphere"])
def test_explained_dots_equal_the_gpu(ctx, shaders, panel):
    """Pixels at the centres of the drawn samples (a grid rarely hits a dot): fill colours, ξ, warps."""
    size = (960, 600)
    values = DEMO.schema.defaults().with_(panel=panel)
    (_, rect, ls), = geo.panels(panel, (0, 0, *size))
    px, scale = geo.label_px(ls), size[1] / 540
    xi = sample_xi(values, values.n_samples, values.seed)
    if panel == "points":
        views = [(geo.points_square(rect, px, scale), geo.SQUARE_LIM, xi)]
    elif panel == "disk":
        lay = geo.disk_squares(rect, px, scale)
        views = [(lay["points_" + k], (-geo.DISK_LIM, geo.DISK_LIM), WARPS[k](xi)[:, :2])
                 for k in ("disk_naive", "disk_uniform")]
    else:
        lay = geo.hemisphere_squares(rect, px, scale)
        views = [(lay[k], (-geo.DISK_LIM, geo.DISK_LIM), WARPS[k](xi)[:, :2])
                 for k in ("hemisphere_uniform", "hemisphere_cosine")]
    assert dot_size(values, len(xi)) * scale > 6
    pixels = []
    for sq, lim, pts in views:
        c = to_pixels(sq, lim, lim, pts)
        pixels += [(int(gx), int(size[1] - gy)) for gx, gy in c[::3]]
    compared, bad = _compare(ctx, shaders, values, size, pixels)
    assert compared >= 20 and not bad, (compared, bad[:4])


@pytest.mark.parametrize(("old", "new"), [
    ("d = exp(log_target(x) - u_log_z); ", "d = exp(log_target(x) - u_log_z) * 1.05; "),
    ("d = texelFetch(u_hist, b, 0).r * u_norm; ", "d = texelFetch(u_hist, b.yx, 0).r * u_norm; "),
])
def test_the_2d_views_check_sees_a_wrong_heat_map(ctx, broken_shaders, old, new):
    lib = broken_shaders.edit("sampling/mh_heat.frag", old, new)
    r = run_check(ctx, DEMO, {c.name: c for c in DEMO.checks}["metropolis_2d_views"], lib)
    assert not r.passed and not r.error and r.value > 0.01, (r.value, r.error)


def test_the_burn_in_check_fails_once_the_chains_have_burnt_in(ctx, shaders):
    """The lesson check is not vacuous: the same check after 128 steps (not 4) no longer rejects."""
    import dataclasses

    from demos.sampling import mh_checks

    check = {c.name: c for c in DEMO.checks}["metropolis_without_burn_in_is_rejected"]
    burnt = dataclasses.replace(check, actual=mh_checks._gpu_last(1, "symmetric", mh_checks.MH_STEPS))
    r = run_check(ctx, DEMO, burnt, shaders)
    assert not r.passed and not r.error and r.value > 0.01, (r.value, r.error)
