"""The brdf demo: CPU references against closed forms and brute force, and its statistical GPU checks
seen to fail for planted biases (a wrong cos θ power, a pdf off by 2, a missing cosine, ...)."""

from __future__ import annotations

import numpy as np
import pytest

from demos.brdf import (
    DEMO,
    albedo,
    albedo_normal_incidence,
    blinn_norm,
    direction,
    evaluate,
    mass_below_horizon,
    material,
    mirror_direction,
    pdf,
    point_light_sum,
    sample,
    sample_weight,
    sampler_cells,
    sphere_irradiance,
    square_irradiance,
)
from demos.brdf.reference import CHECK_MATERIALS
from demos.brdf.scene import square_corners
from viewer import stats
from viewer.check_run import run_check
from viewer.render import instantiate, render_image
from viewer.shaders import ShaderLibrary

CHECKS = {c.name: c for c in DEMO.checks}
RNG = np.random.default_rng(11)


def _upper(n: int) -> np.ndarray:
    d = RNG.normal(size=(n, 3))
    d[:, 2] = np.abs(d[:, 2])
    return d / np.linalg.norm(d, axis=1, keepdims=True)


@pytest.mark.parametrize("name", list(CHECK_MATERIALS))
def test_reciprocity_and_horizon(name):
    m = CHECK_MATERIALS[name]
    wo, wi = _upper(500), _upper(500)
    np.testing.assert_allclose(evaluate(m, wo, wi), evaluate(m, wi, wo), rtol=1e-12)
    below = wi * np.array([1, 1, -1])
    assert (evaluate(m, wo, below) == 0).all()


def test_lambert_and_mirror():
    assert evaluate(material("lambert", kd=0.5), direction(10), direction(70))[0] == pytest.approx(0.5 / np.pi)
    m = material("mirror", ks=0.9)
    wo = direction(35, 20)
    wi, p = sample(m, wo, np.array([[0.3, 0.7]]))
    np.testing.assert_allclose(wi[0], mirror_direction(wo))
    assert np.isinf(p[0]) and evaluate(m, wo, wi)[0] == 0 and pdf(m, wo, wi)[0] == 0
    assert sample_weight(m, wo, np.array([[0.3, 0.7]]))[1][0] == pytest.approx(0.9)
    assert albedo(m, wo)[0] == pytest.approx(0.9)


@pytest.mark.parametrize("name", ["phong", "blinn_phong", "retro"])
def test_albedo_is_kd_plus_ks_at_normal_incidence(name):
    m = CHECK_MATERIALS[name]
    assert albedo(m, direction(0))[0] == pytest.approx(albedo_normal_incidence(m), abs=2e-6)


def test_blinn_normalisation_and_the_popular_approximation():
    for n in (1.0, 10.0, 100.0):
        m = material("blinn_phong", kd=0.0, ks=1.0, n=n)
        assert albedo(m, direction(0))[0] == pytest.approx(1.0, abs=1e-5)
    assert blinn_norm(0.0) == pytest.approx(1 / np.pi)
    assert (10 + 8) / (8 * np.pi) / blinn_norm(10.0) == pytest.approx(1.0748, abs=1e-3)  # 7 % too much


@pytest.mark.parametrize("name", list(CHECK_MATERIALS))
def test_albedo_quadrature_against_brute_force(name):
    m = CHECK_MATERIALS[name]
    wo = np.stack([direction(t) for t in (0, 30, 60, 80)])
    u = RNG.random((400_000, 2))
    for o, a in zip(wo, albedo(m, wo), strict=True):
        _, w = sample_weight(m, o, u)
        assert abs(w.mean() - a) <= 5 * w.std() / np.sqrt(len(w)) + 1e-6
        assert a <= 1.0


@pytest.mark.parametrize("name", list(CHECK_MATERIALS))
def test_cpu_sampler_matches_its_pdf(name):
    m = CHECK_MATERIALS[name]
    for theta in (20.0, 65.0):
        wo = direction(theta, 30.0)
        wi, p = sample(m, wo, RNG.random((300_000, 2)))
        np.testing.assert_allclose(p, pdf(m, wo, wi), rtol=1e-10)
        cells, pool = sampler_cells(m, wo)
        r = stats.chi2_test(wi, lambda d, m=m, wo=wo: pdf(m, wo, d), cells=cells, pool=pool)
        assert r.passed, (name, theta, r.p_value, r.reason)


def test_mass_below_horizon_against_counting():
    for name in ("phong", "blinn_phong", "retro"):
        m = CHECK_MATERIALS[name]
        wo = direction(70.0)
        wi, _ = sample(m, wo, RNG.random((400_000, 2)))
        share = (wi[:, 2] < 0).mean()
        assert mass_below_horizon(m, wo) == pytest.approx(share, abs=4 * np.sqrt(share * (1 - share) / 4e5) + 1e-4)


def test_area_light_references():
    p = np.array([[0.3, 0.0, -0.2], [1.0, 0.0, 0.8]])
    n = np.array([[0.0, 1.0, 0.0]] * 2)
    exact = square_irradiance(p, n, square_corners((0, 1.1, 0), 0.8), 6.0)
    for k, tol in ((64, 1e-4), (2, 0.05)):
        approx = point_light_sum(p, n, "square", (0, 1.1, 0), 0.8, 6.0, k)
        assert np.abs(approx / exact - 1).max() < tol
    assert np.abs(point_light_sum(p, n, "square", (0, 1.1, 0), 0.8, 6.0, 1) / exact - 1).max() > 0.01
    sph = sphere_irradiance(p, n, (0, 1.1, 0), 0.3, 6.0)
    np.testing.assert_allclose(point_light_sum(p, n, "sphere", (0, 1.1, 0), 0.3, 6.0, 256), sph, rtol=1e-3)


# --- GPU ---------------------------------------------------------------------------------------------

def test_every_view_renders(ctx, shaders):
    inst = instantiate(ctx, DEMO, shaders)
    try:
        for view in ("lobe", "radiance", "area"):
            for extra in ({}, {"material": "mirror"}, {"light": "sky", "spp": 2},
                          {"shape": "square", "left": "points"}):
                v = DEMO.schema.defaults()
                v.update({"view": view, **extra})
                inst.demo.values = v
                img = render_image(ctx, inst.demo, (320, 180))
                assert img.std() > 5, (view, extra)
                assert inst.demo.info((320, 180))
    finally:
        inst.release()


def _run(ctx, lib, names):
    return {n: run_check(ctx, DEMO, CHECKS[n], lib) for n in names}


def test_wrong_cos_power_in_the_lobe_sampler_fails_chi2(ctx, broken_shaders):
    """cos α = u^(1/(n+2)) draws cos^(n+1) α for a cos^n α lobe: every lobed χ² fails, Lambert's passes."""
    lib = broken_shaders.edit("brdf/brdf.glsl", "pow(u1, 1.0 / (m.n + 1.0))", "pow(u1, 1.0 / (m.n + 2.0))")
    r = _run(ctx, lib, ["chi2_phong_20", "chi2_blinn_phong_65", "chi2_retro_20", "chi2_lambert_20"])
    for name in ("chi2_phong_20", "chi2_blinn_phong_65", "chi2_retro_20"):
        assert not r[name].passed and not r[name].error and r[name].value < 1e-6, (name, r[name].value)
    assert r["chi2_lambert_20"].passed


def test_uniform_instead_of_cosine_sampling_fails_chi2(ctx, broken_shaders):
    """The diffuse sampler with cos⁰ (uniform) for cos¹: Lambert's χ² fails."""
    cosine = "float r = sqrt(u1);\n    vec3 wi = vec3(r * cos(phi), r * sin(phi), sqrt(max(0.0, 1.0 - u1)));"
    uniform = "float r = sqrt(1.0 - u1 * u1);\n    vec3 wi = vec3(r * cos(phi), r * sin(phi), u1);"
    lib = broken_shaders.edit("brdf/brdf.glsl", cosine, uniform)
    r = run_check(ctx, DEMO, CHECKS["chi2_lambert_65"], lib)
    assert not r.passed and r.value < 1e-6


def test_pdf_off_by_two_fails(ctx, broken_shaders):
    lib = broken_shaders.edit("brdf/brdf.glsl", "    return p;\n}", "    return 2.0 * p;\n}")
    r = _run(ctx, lib, ["pdf", "albedo", "rendering_equation_sky_phong"])
    assert all(not x.passed and not x.error for x in r.values()), {k: x.value for k, x in r.items()}


def test_the_popular_blinn_phong_factor_breaks_energy_conservation(ctx, broken_shaders):
    lib = broken_shaders.edit("brdf/brdf.glsl", "return blinn_norm(m.n) * safe_pow",
                              "return (m.n + 8.0) / (8.0 * PI) * safe_pow")
    r = _run(ctx, lib, ["energy_conservation", "evaluate"])
    assert not r["energy_conservation"].passed and r["energy_conservation"].value < 1e-6
    assert not r["evaluate"].passed


def test_missing_cosine_in_the_estimator_fails_the_rendering_equation(ctx, broken_shaders):
    lib = broken_shaders.edit("brdf/brdf.glsl", "f * max(s.z, 0.0) / s.w", "f / s.w")
    r = _run(ctx, lib, ["rendering_equation_sky_phong", "albedo"])
    assert all(not x.passed for x in r.values()), {k: x.value for k, x in r.items()}


def test_area_light_biases_fail(ctx, broken_shaders):
    """A missing cos θ_l when sampling by area, and a solid angle off by 2."""
    lib = broken_shaders.edit("brdf/area.frag", "return cos_l > 0.0 ? g * cos_l / (dist * dist) * area : 0.0;",
                              "return cos_l > 0.0 ? g / (dist * dist) * area : 0.0;")
    lib = broken_shaders.edit("brdf/area.frag", "return arriving(m, p, n, wo, tx, bx, q, w, dist) * omega;",
                              "return arriving(m, p, n, wo, tx, bx, q, w, dist) * 2.0 * omega;")
    r = _run(ctx, lib, ["area_square_by_area", "area_sphere_by_area", "area_square_by_solid_angle",
                        "area_points_sum", "area_sphere_by_solid_angle"])
    for name in ("area_square_by_area", "area_sphere_by_area", "area_square_by_solid_angle", "area_points_sum"):
        assert not r[name].passed and not r[name].error, (name, r[name].value)
    assert r["area_sphere_by_solid_angle"].passed  # the cone sampler was not touched


def test_welch_check_fails_for_a_biased_estimator(ctx, broken_shaders):
    """The cone's pdf off by 2: the two estimators of the occluded scene disagree (Welch), and the
    unoccluded one misses the exact answer. (A 10 % bias fails the exact check but only 0.1 % of
    Welch's pixels: by-area noise at 256 samples hides it, so the Welch check is the weaker one.)"""
    lib = broken_shaders.edit("brdf/area.frag", "* 2.0 * PI * (1.0 - cos_max);", "* 2.0 * PI * (1.0 - cos_max) * 2.0;")
    r = _run(ctx, lib, ["area_vs_solid_angle_welch", "area_sphere_by_solid_angle"])
    assert all(not x.passed for x in r.values()), {k: x.value for k, x in r.items()}


def test_failing_chi2_writes_histogram_density_and_difference(ctx, broken_shaders, tmp_path):
    lib = broken_shaders.edit("brdf/brdf.glsl", "pow(u1, 1.0 / (m.n + 1.0))", "pow(u1, 1.0 / (m.n + 2.0))")
    r = run_check(ctx, DEMO, CHECKS["chi2_phong_65"], lib, artifacts=tmp_path)
    assert {p.name for p in r.artifacts} == {"reference.png", "gpu.png", "diff.png"}


def test_checks_use_the_shaders_on_disk(ctx):
    """A fresh library over the real shaders passes the cheap checks (the breakage tests edit copies)."""
    from viewer.paths import SHADER_ROOT

    r = _run(ctx, ShaderLibrary(SHADER_ROOT), ["evaluate", "sample", "lobe_vertices"])
    assert all(x.passed for x in r.values())
