"""The brdf demo's declared checks and their CPU sides.

GPU sides call the demo's GLSL paths: ``gpu_capture`` / ``gpu_samples`` (transform feedback of
``brdf.glsl``), ``gpu_albedo`` (``mc.frag``), ``radiance_estimate`` / ``area_estimate`` (the float
passes the window displays) and ``lobe_vertices`` (the displayed lobe mesh). Monte Carlo output is
checked statistically (:mod:`viewer.stats`), seeded, so every run gives the same numbers.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from demos.brdf import reference as ref
from demos.brdf import scene
from demos.brdf.displayed import area_classes, cpu_area_classes, cpu_frame, lobe_frame, shown_frame
from demos.brdf.low_n import cpu_low_n, gpu_low_n
from demos.brdf.reference import CAMERA_DEFAULTS, CHECK_MATERIALS
from viewer.camera import OrbitCamera
from viewer.check_run import CheckRun
from viewer.checks import Check, ImageClose, MaxRelativeError, ScalarAtLeast
from viewer.stats import AtMostWithinCI, Chi2Fit, ImageWithinCI, MeanWithinCI, WelchImages, direction_histogram

SEED = 7
PAIRS = 2048
CHI2_N = 1_000_000
CHI2_ANGLES = (20.0, 65.0)
CHI2_MATERIALS = ("lambert", "phong", "blinn_phong", "retro")
CHI2_TESTS = len(CHI2_MATERIALS) * len(CHI2_ANGLES)
ALBEDO = (0.0, 85.0 / 11, 12)  # θo = 0°, 7.7°, ..., 85°
ALBEDO_REPLICAS, ALBEDO_SPP = 32, 256
FULL = {  # kd + ks = 1: the most energy a material of the demo may reflect
    "lambert": {"type": "lambert", "kd": 1.0},
    "phong": {"type": "phong", "kd": 0.3, "ks": 0.7, "n": 4.0},
    "blinn_phong": {"type": "blinn_phong", "kd": 0.2, "ks": 0.8, "n": 10.0},
    "retro": {"type": "retro", "kd": 0.5, "ks": 0.5, "n": 2.0},
}
MIRROR = {"type": "mirror", "ks": 0.9}


def check_camera() -> OrbitCamera:
    return OrbitCamera(**CAMERA_DEFAULTS)


# --- BRDF, pdf, samples: GLSL against numpy ------------------------------------------------------

def _upper(rng: np.random.Generator, n: int) -> np.ndarray:
    d = rng.normal(size=(n, 3))
    d[:, 2] = np.abs(d[:, 2]) + 1e-3
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def pairs(m: ref.Material) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(wo, wi, u)`` for the equality checks: random upper directions, half of the ωi drawn from the
    material's own sampler so that the lobe's peak is well covered (below-horizon ones replaced)."""
    rng = np.random.default_rng(SEED)
    wo, wi, u = _upper(rng, PAIRS), _upper(rng, PAIRS), rng.random((PAIRS, 2))
    if m["type"] != "mirror":
        s, _ = ref.sample(m, wo[: PAIRS // 2], u[PAIRS // 2:])
        s[s[:, 2] <= 1e-3] = wi[: PAIRS // 2][s[:, 2] <= 1e-3]
        wi[: PAIRS // 2] = s
    return wo, wi, u


_ALL = {**CHECK_MATERIALS, "mirror": MIRROR}


def _gpu_column(col: int, mats: tuple[str, ...]) -> Callable[[CheckRun], np.ndarray]:
    def actual(run: CheckRun) -> np.ndarray:
        out = [run.demo.gpu_capture(_ALL[k], *pairs(_ALL[k]))[:, col] for k in mats]
        return np.stack([o / _scale(k, col) for o, k in zip(out, mats, strict=True)], 1)
    return actual


def _scale(k: str, col: int) -> float:
    m = _ALL[k]
    wo, wi, _ = pairs(m)
    v = ref.evaluate(m, wo, wi) if col in (0, 2) else ref.pdf(m, wo, wi)
    return max(float(np.abs(v).max()), 1e-12)


def _cpu(kind: str, mats: tuple[str, ...]) -> Callable[[CheckRun], np.ndarray]:
    def expected(run: CheckRun) -> np.ndarray:
        cols = []
        for k in mats:
            m = _ALL[k]
            wo, wi, _ = pairs(m)
            v = ref.evaluate(m, wo, wi) if kind == "f" else ref.pdf(m, wo, wi)
            cols.append(v / _scale(k, 0 if kind == "f" else 1))
        return np.stack(cols, 1)
    return expected


def gpu_samples_small(run: CheckRun) -> np.ndarray:
    """GLSL ``brdf_sample`` directions for each material (mirror included): ``(2048, 15)``."""
    return np.hstack([run.demo.gpu_capture(_ALL[k], *pairs(_ALL[k]))[:, 4:7] for k in (*CHI2_MATERIALS, "mirror")])


def cpu_samples_small(run: CheckRun) -> np.ndarray:
    cols = []
    for k in (*CHI2_MATERIALS, "mirror"):
        wo, _, u = pairs(_ALL[k])
        cols.append(ref.sample(_ALL[k], wo, u)[0])
    return np.hstack(cols)


def gpu_lobe(run: CheckRun) -> np.ndarray:
    """The displayed lobe's vertices (dir · f / f_max) and f / f_max: ``(n, 4)``."""
    out = run.demo.lobe_vertices(run.values)
    return np.hstack([out[:, :3], out[:, 3:] / max(float(out[:, 3].max()), 1e-12)])


def cpu_lobe(run: CheckRun) -> np.ndarray:
    from demos.brdf.lobe_view import LOBE_RES, hemisphere_mesh

    v = run.values
    m = ref.material(v.material, v.kd, v.ks, v.n)
    d, _ = hemisphere_mesh(*LOBE_RES)
    f = ref.evaluate(m, d, ref.direction(v.theta_i, v.phi_i)[None])
    r = f / max(float(f.max()), 1e-12)
    return np.hstack([d * r[:, None], r[:, None]])


# --- χ² of the GLSL samplers ---------------------------------------------------------------------

def _chi2_gpu(k: str, theta: float) -> Callable[[CheckRun], dict]:
    def actual(run: CheckRun) -> dict:
        m, wo = CHECK_MATERIALS[k], ref.direction(theta, 30.0)
        u = np.random.default_rng(SEED + int(theta)).random((CHI2_N, 2))
        s = run.demo.gpu_samples(m, wo, u)[:, :3]
        finite = np.isfinite(s).all(axis=1)
        at = ref.pdf(m, wo, s[finite])
        return {"image": direction_histogram(s[finite]), "zero_pdf": int((~(at > 0)).sum()),
                "non_finite": int((~finite).sum())}
    return actual


def _chi2_cpu(k: str, theta: float) -> Callable[[CheckRun], dict]:
    def expected(run: CheckRun) -> dict:
        cells, pool = ref.sampler_cells(CHECK_MATERIALS[k], ref.direction(theta, 30.0))
        return {"image": cells * CHI2_N, "mass": float(cells.sum()), "pool": pool}
    return expected


# --- albedo and energy conservation ----------------------------------------------------------------

def _albedo_gpu(mats: dict) -> Callable[[CheckRun], dict]:
    def actual(run: CheckRun) -> dict:
        est, se = [], []
        for i, m in enumerate(mats.values()):
            r = run.demo.gpu_albedo(m, ALBEDO, ALBEDO_REPLICAS, ALBEDO_SPP, SEED + i)[..., 0]  # (replicas, angles)
            est.append(r.mean(axis=0))
            se.append(r.std(axis=0, ddof=1) / np.sqrt(ALBEDO_REPLICAS))
        return {"image": np.stack(est), "se": np.stack(se)}
    return actual


def _albedo_cpu(mats: dict) -> Callable[[CheckRun], np.ndarray]:
    def expected(run: CheckRun) -> np.ndarray:
        th = np.radians(ALBEDO[0] + ALBEDO[1] * np.arange(ALBEDO[2]))
        wo = np.stack([np.sin(th), np.zeros_like(th), np.cos(th)], 1)
        return np.stack([ref.albedo(m, wo) for m in mats.values()])
    return expected


# --- the pictures: the sphere under the sun and the sky --------------------------------------------

def gpu_sphere(run: CheckRun) -> np.ndarray:
    est = run.demo.radiance_estimate(run.values, check_camera(), run.size)
    return est[..., 0] / _sphere_scale(run)


def _sphere_scale(run: CheckRun) -> float:
    v = run.values
    return max(float(v.sun_e) * float(ref.evaluate(ref.material(v.material, v.kd, v.ks, v.n),
                                                    np.array([[0, 0, 1.0]]), np.array([[0, 0, 1.0]]))[0]), 1e-9)


def cpu_sphere(run: CheckRun) -> dict:
    v = run.values
    hits = scene.sphere_hits(check_camera(), run.size)
    img = np.zeros(hits["covered"].shape)
    m = ref.material(v.material, v.kd, v.ks, v.n)
    img[hits["covered"]] = scene.sun_radiance(m, hits, scene.sun_direction(v.theta_i, v.phi_i), v.sun_e)
    return {"image": img / _sphere_scale(run), "edge": hits["edge"]}


def gpu_sky(run: CheckRun) -> dict:
    est = run.demo.radiance_estimate(run.values, check_camera(), run.size)
    hits = scene.sphere_hits(check_camera(), run.size)
    return {"image": est[..., 0], "se": np.sqrt(np.maximum(est[..., 1], 0) / run.values.spp), "n": run.values.spp,
            "ignore": ~hits["covered"] | hits["edge"]}


def cpu_sky(run: CheckRun) -> dict:
    v = run.values
    hits = scene.sphere_hits(check_camera(), run.size)
    img = np.zeros(hits["covered"].shape)
    img[hits["covered"]] = ref.reflected_radiance_sky(ref.material(v.material, v.kd, v.ks, v.n), hits["wo"], v.sky)
    return {"image": img, "ignore": ~hits["covered"] | hits["edge"]}


# --- area lights -------------------------------------------------------------------------------------

def _floor(run: CheckRun) -> dict:
    v = run.values
    return scene.floor_hits(check_camera(), run.size, (0, v.light_height, 0), v.light_size, v.shape)


def _floor_image(hits: dict, values: np.ndarray) -> np.ndarray:
    img = np.zeros(hits["covered"].shape)
    img[hits["covered"]] = values
    return img


def _exact_floor(run: CheckRun) -> dict:
    """Exact L_o = kd E / π on the floor (Lambert, nothing occludes); pixels off the floor or next to an
    outline are ignored."""
    v, hits = run.values, _floor(run)
    p, n = hits["p"], hits["n"]
    c = (0.0, v.light_height, 0.0)
    e = (scene.square_irradiance(p, n, scene.square_corners(c, v.light_size), v.le) if v.shape == "square"
         else scene.sphere_irradiance(p, n, c, v.light_size, v.le))
    return {"image": _floor_image(hits, v.kd / np.pi * e), "ignore": ~hits["covered"] | hits["edge"]}


def _area_gpu(estimator: str) -> Callable[[CheckRun], dict]:
    def actual(run: CheckRun) -> dict:
        est = run.demo.area_estimate(run.values, check_camera(), run.size, estimator)
        hits = _floor(run)
        spp = run.values.spp if estimator != "points" else 1
        return {"image": est[..., 0], "se": np.sqrt(np.maximum(est[..., 1], 0) / spp), "var": est[..., 1],
                "n": spp, "ignore": ~hits["covered"] | hits["edge"]}
    return actual


def _pooled_gpu(estimator: str) -> Callable[[CheckRun], dict]:
    """The mean of the displayed estimate over the floor and its standard error ``√(Σ se²)/m``: ``(1,)``."""
    def actual(run: CheckRun) -> dict:
        out = _area_gpu(estimator)(run)
        keep = ~out["ignore"]
        return {"image": out["image"][keep].mean(keepdims=True),
                "se": np.sqrt((out["se"][keep] ** 2).sum(keepdims=True)) / keep.sum()}
    return actual


def _pooled_exact(run: CheckRun) -> np.ndarray:
    e = _exact_floor(run)
    return e["image"][~e["ignore"]].mean(keepdims=True)


def _points_gpu(run: CheckRun) -> np.ndarray:
    """The point-light sum on the floor pixels away from outlines: ``(m,)``."""
    out = _area_gpu("points")(run)
    return out["image"][~out["ignore"]]


def _exact_points(run: CheckRun) -> np.ndarray:
    e = _exact_floor(run)
    return e["image"][~e["ignore"]]


def cpu_point_sum(run: CheckRun) -> np.ndarray:
    v, hits = run.values, _floor(run)
    keep = (~hits["edge"])[hits["covered"]]
    e = scene.point_light_sum(hits["p"][keep], hits["n"][keep], v.shape, (0, v.light_height, 0), v.light_size,
                              v.le, v.k)
    return v.kd / np.pi * e


def variance_ratio(run: CheckRun) -> np.ndarray:
    """Mean variance of one sample by area over by solid angle on the floor: ``[ratio, var_A, var_Ω]``."""
    a, s = _area_gpu("area")(run), _area_gpu("solid_angle")(run)
    keep = ~a["ignore"]
    va, vs = a["var"][keep].mean(), s["var"][keep].mean()
    return np.array([va / max(vs, 1e-300), va, vs])


def _welch_side(estimator: str) -> Callable[[CheckRun], dict]:
    def side(run: CheckRun) -> dict:
        est = run.demo.area_estimate(run.values, check_camera(), run.size, estimator)
        return {"image": est[..., 0], "var": est[..., 1], "n": run.values.spp}
    return side


def _none(run: CheckRun) -> np.ndarray:
    return np.zeros(1)


_LAMBERT_AREA = {"view": "area", "material": "lambert", "kd": 0.8, "occluder": False, "spp": 256, "le": 6.0,
                 "light_height": 1.1}
_SPHERE = {**_LAMBERT_AREA, "shape": "sphere", "light_size": 0.35}
_SQUARE = {**_LAMBERT_AREA, "shape": "square", "light_size": 0.8}
_SKY = {"view": "radiance", "light": "sky", "sky": 1.0, "spp": 256}


def _m(k: str) -> dict:
    m = CHECK_MATERIALS[k]
    return {"material": m["type"], "kd": m.get("kd", 0.0), "ks": m.get("ks", 0.0), "n": m.get("n", 1.0)}


_EQ_WHY = ("float32 GLSL against float64 numpy on 2048 (ωo, ωi) pairs per material, half of them drawn from "
           "the lobe so its peak is covered; each column is divided by its largest value. Measured {}: "
           "pow() in float32 near the peak; a wrong normalisation or exponent is off by ≥ 1e-2")

CHECKS: tuple[Check, ...] = (
    Check("evaluate", _gpu_column(0, CHI2_MATERIALS), _cpu("f", CHI2_MATERIALS), MaxRelativeError(2e-5, scale=1.0),
          _EQ_WHY.format("4.6e-6"), size=(8, 8), what="buffer"),
    Check("evaluate_low_n_and_horizon", gpu_low_n, cpu_low_n, MaxRelativeError(2e-5),
          _EQ_WHY.format("< 1e-6") + "; n = 1: the normalisations (Blinn–Phong's N(n)) vary most with n; a "
          "quarter of ωi and of ωo below the horizon, where f_r = 0", size=(8, 8), what="buffer"),
    Check("pdf", _gpu_column(1, CHI2_MATERIALS), _cpu("pdf", CHI2_MATERIALS), MaxRelativeError(1e-4, scale=1.0),
          _EQ_WHY.format("3.6e-5") + " (ωi above the horizon, where Blinn–Phong's 1/(4 ωo·H) stays finite)",
          size=(8, 8), what="buffer"),
    Check("reciprocity", _gpu_column(2, CHI2_MATERIALS), _cpu("f", CHI2_MATERIALS), MaxRelativeError(2e-5, scale=1.0),
          "the GLSL f(ωi, ωo) against numpy's f(ωo, ωi): every BRDF here is reciprocal, so swapped arguments "
          "agree to float32 precision (measured 4.6e-6); a lobe about R(ωi) instead of a symmetric one "
          "breaks this by O(1)", size=(8, 8), what="buffer"),
    Check("sample", gpu_samples_small, cpu_samples_small, MaxRelativeError(5e-4, scale=1.0),
          "GLSL brdf_sample(ωo, u) against numpy's for the same u, mirror included: directions agree to 1.0e-5 "
          "(measured; √(1 − cos²α) in float32 near the lobe's axis can reach 1e-4); a wrong warp moves them by ≥ 1e-2",
          size=(8, 8), what="buffer"),
    Check("lobe_vertices", gpu_lobe, cpu_lobe, MaxRelativeError(1e-4, scale=1.0),
          "the displayed lobe mesh (lobe.vert, captured) against dir·f/f_max from numpy at the default "
          "material and light (measured 2.1e-6); f in the wrong argument order moves the peak",
          size=(8, 8), what="buffer"),
    *(Check(f"chi2_{k}_{int(t)}", _chi2_gpu(k, t), _chi2_cpu(k, t), Chi2Fit(tests=CHI2_TESTS),
            f"10⁶ GLSL samples for θo = {t:.0f}° binned on 32×64 (μ, φ) cells against the pdf integrated "
            "per cell (8×8 Gauss–Legendre; Blinn–Phong's lower hemisphere pooled into one bin whose mass is "
            "integrated over H, as its density is singular at −ωo); α = 0.01 Šidák-corrected over the 8 "
            "tests; 10⁶ samples take 0.1 s on llvmpipe, and find a cos^1.05 for cos error",
            params=_m(k), size=(8, 8), what="buffer")
      for k in CHI2_MATERIALS for t in CHI2_ANGLES),
    Check("albedo", _albedo_gpu(CHECK_MATERIALS), _albedo_cpu(CHECK_MATERIALS), MeanWithinCI(),
          "GPU Monte Carlo ρ(θo) (mc.frag, 32 replicas × 256 samples, 12 angles × 4 materials) within its "
          "confidence interval of the CPU quadrature (error < 1e-6), z-tests Šidák-corrected over the 48; "
          "the Lambert estimate has no variance and must equal kd", size=(8, 8), what="buffer"),
    Check("energy_conservation", _albedo_gpu(FULL), _none, AtMostWithinCI(limit=1.0),
          "materials with kd + ks = 1 (the most the panel allows): no GPU albedo may be significantly above 1 "
          "(one-sided z-tests, Šidák over 48); normal incidence reaches exactly 1 for the normalised lobes, "
          "the (n+8)/8π Blinn–Phong factor would give 1.07", size=(8, 8), what="buffer"),
    Check("sphere_sun", gpu_sphere, cpu_sphere, ImageClose(tol=1e-4, max_fraction=0.0),
          "the radiance view's float pass (what is displayed) against numpy ray casting and f E cos θi, "
          "divided by the brightest possible value; float32 against float64 (measured ≤ 3.1e-5, in the "
          "highlight where pow(R·ωi, n) amplifies the rounding); pixels within 2 % of the silhouette are left out",
          params={"view": "radiance", "light": "sun", **_m("phong")},
          size=(64, 64), what="image"),
    *(Check(f"rendering_equation_sky_{k}", gpu_sky, cpu_sky, ImageWithinCI(),
            "the displayed sky estimate (256 samples per pixel) within its confidence interval of L ρ(ωo) "
            "(the rendering equation under a uniform sky, ρ by quadrature) at ≥ 99.75 % of ~2400 pixels "
            "(t-tests, Šidák over the pixels; measured: all pass)",
            params={**_SKY, **_m(k)}, size=(64, 64), what="image")
      for k in ("lambert", "phong", "retro")),
    *(Check(f"radiance_{name}_displayed", shown_frame, cpu_frame, ImageClose(2.5 / 255, 0.0),
            "the frame the window shows (sphere, and under the sky its standard-error heat map) against numpy "
            "with the shader's own seeds: equal to the 8-bit display's rounding (silhouette and arrow aside)",
            params={"view": "radiance", "render_scale": 1.0, **over}, size=(64, 24) if "sky" in name else (32, 24))
      for name, over in (("sun", {"material": "blinn_phong", "n": 8.0, "exposure": 1.5}),
                         ("sky_lambert", {"light": "sky", "material": "lambert", "kd": 0.8, "spp": 4}),
                         ("sky_retro", {"light": "sky", "material": "retro", "kd": 0.2, "ks": 0.8, "n": 6.0,
                                        "spp": 4}))),
    Check("lobe_displayed", shown_frame, lobe_frame, ImageClose(2.5 / 255, 0.0),
          "the lobe view's pixels (the lobe's colours, the panels, the slices' backgrounds) against the "
          "inspector's CPU computation, away from silhouettes and lines", params={"n": 6.0}, size=(72, 48)),
    Check("area_what_is_seen", area_classes, cpu_area_classes, ImageClose(1e-4, 0.0),
          "which surface each pixel of the displayed area pass shows (floor, ball, the light's underside L_e "
          "or top 0.1 L_e, nothing) against a numpy ray cast: exact away from outlines",
          params={"view": "area", "shape": "square", "light_size": 0.8, "left": "points", "k": 1},
          size=(48, 36)),
    Check("area_points_sum", _points_gpu, cpu_point_sum, MaxRelativeError(5e-5),
          "the displayed K×K point-light sum (K = 3) against numpy's: the same midpoint rule (measured "
          "1.4e-5, float32 sums of 1/d²)", params={**_SQUARE, "left": "points", "k": 3}, size=(64, 48), what="buffer"),
    Check("area_points_converge", _points_gpu, _exact_points, MaxRelativeError(2e-3),
          "K = 16 point lights against Lambert's exact polygon formula: the midpoint rule's O(1/K²) error "
          "(measured 5.0e-4; K = 1 gives 0.1)", params={**_SQUARE, "left": "points", "k": 16}, size=(64, 48),
          what="buffer"),
    *(Check(f"area_{shape}_by_{est}", _area_gpu(est), _exact_floor, ImageWithinCI(),
            f"the displayed {est.replace('_', ' ')} estimate (256 samples per pixel) of a {shape} light within "
            "its confidence interval of the exact irradiance (Lambert floor, no occluder) at ≥ 99.75 % of "
            "~1360 pixels (t-tests, Šidák over the pixels: a single max-|z| test is too strict for by-area "
            "samples, half of them 0)",
            params={**(_SQUARE if shape == "square" else _SPHERE), "left": est}, size=(64, 48), what="image")
      for shape in scene.SHAPES for est in ("area", "solid_angle")),
    *(Check(f"area_{shape}_by_{est}_pooled", _pooled_gpu(est), _pooled_exact, MeanWithinCI(),
            "the same estimate's mean over the floor within its pooled confidence interval (z-test, "
            "p ≥ 0.01): per-pixel tests miss a few-% bias that ~1360 pixels together resolve",
            params={**(_SQUARE if shape == "square" else _SPHERE), "left": est}, size=(64, 48), what="scalar")
      for shape in scene.SHAPES for est in ("area", "solid_angle")),
    Check("solid_angle_beats_area", variance_ratio, _none, ScalarAtLeast(5.0),
          "a spherical light by area wastes the far half and carries 1/d² and cos θ_l: the variance of one "
          "sample is 460× that by solid angle on a Lambert floor (measured 463); 5 only asks that "
          "solid-angle sampling wins clearly, whatever the light's size",
          params=_SPHERE, size=(64, 48), what="scalar"),
    Check("area_vs_solid_angle_welch", _welch_side("area"), _welch_side("solid_angle"), WelchImages(),
          "with the ball casting its soft shadow (no exact answer), the two unbiased estimators must agree: "
          "Welch's t-test per pixel, Šidák over the image, ≥ 99.75 % of pixels pass",
          params={**_SPHERE, "occluder": True}, size=(64, 48), what="image"),
)
