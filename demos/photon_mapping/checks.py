"""The photon-mapping demo's declared checks and their CPU sides.

GPU sides read the photons the photons view draws (``gpu_photons``: ``photons.vert`` by transform
feedback); the k-d tree and the estimate then run on those GPU photons and are compared with brute
force and with the exact irradiance of the light on the floor of the empty box.
"""

from __future__ import annotations

import numpy as np

from demos.photon_mapping import estimate as est
from demos.photon_mapping import reference as ref
from demos.photon_mapping import scene
from demos.photon_mapping.pathtrace import path_trace
from demos.photon_mapping.reference import GLOBAL
from viewer.check_run import CheckRun
from viewer.checks import Agreement, Check, ImageClose, ScalarAtLeast, ScalarAtMost

SEED = 7
KNN_QUERIES, KNN_K = 600, 40
LOW, HIGH = (12, 16), (16, 64)  # (log₂ N, n) of the coarse and the fine flat-patch estimate
RATIO_MIN = 1.8
ERROR_MAX = 0.2
MEAN_MAX = 0.03


def _photons(run: CheckRun, log2: int | None = None, **over) -> np.ndarray:
    values = run.values.with_(**({"photons_log2": log2} if log2 else {}), **over)
    return run.demo.gpu_photons(CheckRun(run.ctx, run.demo, values, run.size))


# --- 1. power -----------------------------------------------------------------------------------

def gpu_power_error(run: CheckRun) -> np.ndarray:
    """``max_c |Σ_p Φ_p,c / Φ − 1|`` over the GPU's emitted photons."""
    total = ref.emitted_power(_photons(run))
    return np.array([np.abs(total / run.values.power - 1.0).max()])


def _nothing(run: CheckRun) -> np.ndarray:
    return np.zeros(1)


# --- 2. GPU photons against the CPU tracer --------------------------------------------------------

def _normalised(records: np.ndarray, v) -> np.ndarray:
    """Records with powers in units of Φ/N (so that float tolerances mean the same at any N)."""
    r = np.array(records, dtype=np.float64)
    r[:, :, 4:7] /= v.power / 2 ** v.photons_log2
    return r


def gpu_records(run: CheckRun) -> np.ndarray:
    return _normalised(_photons(run), run.values)


def cpu_records(run: CheckRun) -> np.ndarray:
    v = run.values
    recs = ref.trace_photons(2 ** v.photons_log2, v.seed, v.power, v.sphere == "glass", v.objects)
    return _normalised(recs, v)


# --- 3. k-d tree against brute force ------------------------------------------------------------------

def _knn_case(run: CheckRun) -> tuple[np.ndarray, np.ndarray]:
    """The GPU's global-map photons and query points near them (photons moved by up to 5 cm)."""
    pos, _, _ = ref.photon_map(_photons(run), (GLOBAL,))
    rng = np.random.default_rng(SEED)
    queries = pos[rng.integers(0, len(pos), KNN_QUERIES)] + rng.uniform(-0.05, 0.05, (KNN_QUERIES, 3))
    return pos, queries


def gpu_knn(run: CheckRun) -> np.ndarray:
    pos, queries = _knn_case(run)
    return ref.knn(ref.build_kdtree(pos), queries, KNN_K)[0]


def brute_knn(run: CheckRun) -> np.ndarray:
    pos, queries = _knn_case(run)
    return ref.brute_force_knn(pos, queries, KNN_K)[0]


# --- 4. the estimate converges on the flat patch ------------------------------------------------------

def _patch_error(run: CheckRun, log2: int, n: int) -> float:
    return ref.flat_patch_error(_photons(run, log2, objects=False), run.values.power, n)


def gpu_error_ratio(run: CheckRun) -> np.ndarray:
    return np.array([_patch_error(run, *LOW) / _patch_error(run, *HIGH)])


def gpu_fine_error(run: CheckRun) -> np.ndarray:
    return np.array([_patch_error(run, *HIGH)])


# --- 5. the estimate against the displayed path tracer -----------------------------------------------

def gpu_mean_difference(run: CheckRun) -> np.ndarray:
    """``max_c |mean L̂_c / mean L_ref,c − 1|`` of the photon-map picture against the GPU's path-traced
    reference (the program the reference view draws), same camera and size, over the pixels that do not
    see the light (pixel centres against jittered samples would make its edges differ)."""
    from viewer.camera import OrbitCamera

    camera = OrbitCamera(**ref.CAMERA_DEFAULTS)
    reference = run.demo.reference(run.size, camera)
    estimate = run.demo.estimate(run.size, camera).radiance
    from viewer.compare import dilate

    keep = ~dilate((estimate.max(-1) > 2.0) | (reference.max(-1) > 2.0), 1)  # the light and its edge pixels
    ratio = estimate[keep].mean(0) / reference[keep].mean(0)
    return np.array([np.abs(ratio - 1.0).max()])


# --- 6. the displayed views, pixel by pixel --------------------------------------------------------

def shown_frame(run: CheckRun) -> np.ndarray:
    """The window's frame without labels (one view filling it), RGB in [0, 1]."""
    return run.render().astype(np.float64) / 255.0


def _camera(size: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    from viewer.camera import OrbitCamera

    cam = OrbitCamera(**ref.CAMERA_DEFAULTS)
    return cam.view(), cam.projection(size[0] / max(size[1], 1))


def _cpu_estimate(run: CheckRun) -> est.EstimateImage:
    """The picture from numpy's photons (same seeds as the GPU's) at the check's size (render_scale 1)."""
    v = run.values
    recs = ref.trace_photons(2 ** v.photons_log2, v.seed, v.power, v.sphere == "glass", v.objects)
    view, proj = _camera(run.size)
    return est.estimate_image(est.build_maps(recs), view, proj, run.size, v.power, v.n, v.n_caustic, v.mode,
                              v.sphere == "glass", v.objects)


def estimate_frame(run: CheckRun) -> np.ndarray:
    return est.srgb(_cpu_estimate(run).radiance * run.values.exposure)


def radius_frame(run: CheckRun) -> np.ndarray:
    from demos.photon_mapping.views import RAMP

    r = _cpu_estimate(run).radius.astype(np.float64)
    colour = est.ramp_colour(np.clip(r / est.radius_range(r), 0, 1), RAMP)
    return np.where((r > 0)[..., None], colour, np.asarray(scene.BACKGROUND))


def reference_frame(run: CheckRun) -> np.ndarray:
    v = run.values
    view, proj = _camera(run.size)
    img = path_trace(np.linalg.inv(proj @ view), np.linalg.inv(view)[:3, 3], run.size,
                     scene.light_radiance(v.power), v.spp, v.seed, v.sphere == "glass", v.objects)
    return est.srgb(img * v.exposure)


def backdrop_frame(run: CheckRun) -> dict:
    """The photons view's backdrop ``albedo × (0.22 + 0.3 |n·d|)`` by ray casting pixel centres; the light
    (where the emitted photons are drawn) and every outline are left out."""
    from viewer.compare import dilate, edge_mask
    from viewer.rays import generate_rays

    v = run.values
    view, proj = _camera(run.size)
    eye, d = generate_rays(view, proj, run.size)
    d = d.reshape(-1, 3)
    _, ids, n = scene.intersect(np.tile(eye, (len(d), 1)), d, spheres=v.objects)
    base = np.where((ids == scene.ID_SPECULAR)[:, None], (0.35, 0.4, 0.45), scene.albedo(ids))
    base = np.where((ids == scene.ID_LIGHT)[:, None], 1.0, base)
    img = base * (0.22 + 0.3 * np.abs(np.sum(n * d, 1)))[:, None]
    img = np.where((ids < 0)[:, None], 0.0, img).reshape(run.size[1], run.size[0], 3)
    labels = ids.reshape(run.size[1], run.size[0])
    return {"image": img, "ignore": dilate(labels == scene.ID_LIGHT, 2) | edge_mask(labels, 1)}


_WHY_SHOWN = ("the frame the window shows against numpy's same computation: the estimate (and r) is numpy's "
              "k-d tree search over the photons, the GPU's photons equal numpy's but for a grazing few "
              "(0.2 %), which may move a handful of pixels; the rest is the display's 8-bit rounding")

_BASE = {"seed": SEED, "photons_log2": 12, "power": 25.0}

CHECKS = (
    Check("photon_power", gpu_power_error, _nothing, ScalarAtMost(1e-5, name="|ΣΦ_p/Φ − 1|"),
          "Each of the N photons leaves the light with Φ/N, so the emitted photons sum to Φ; float32 Φ/N "
          "summed in float64 is exact to ~1e-7 (a shader that forgets ÷ N is off by N − 1).",
          params=_BASE, what="scalar"),
    Check("photons_gpu_cpu_glass", gpu_records, cpu_records, ImageClose(1e-3, 2e-3, name="share of records off"),
          "Same seeds, same PCG integers: the GPU's photon records (position, kind, power/(Φ/N), surface) "
          "equal numpy's to float32 rounding (measured max 2e-4 over 4096 photons × 7 vertices); a photon "
          "whose float32 path grazes an edge may branch differently, so 0.2 % of records may differ.",
          params=_BASE, what="buffer"),
    Check("photons_gpu_cpu_mirror", gpu_records, cpu_records, ImageClose(1e-3, 2e-3, name="share of records off"),
          "As for glass, with the mirror ball (measured: 1 photon in 16384 took another branch).",
          params={**_BASE, "sphere": "mirror"}, what="buffer"),
    Check("kdtree_equals_brute_force", gpu_knn, brute_knn, Agreement(1.0, name="share of neighbours equal"),
          f"The k-d tree search is exact: the {KNN_K} nearest of {KNN_QUERIES} queries among the GPU's "
          "global-map photons must be the brute-force ones, index for index (same dx²+dy²+dz², ties by "
          "index); a search that skips the far side of a split misses neighbours.",
          params=_BASE, what="buffer"),
    Check("estimate_error_falls", gpu_error_ratio, _nothing,
          ScalarAtLeast(RATIO_MIN, name="RMSE(2¹², n=16) / RMSE(2¹⁶, n=64)"),
          "On the empty box's floor (exact L = ρE/π by Lambert's polygon formula), 16× the photons with 4× "
          "n halves r: noise ∝ 1/√n halves and the bias ∝ r² quarters, so the RMSE must fall ≥ 1.8× "
          "(measured 2.08 at the check's seed 7, 2.27–2.60 at seeds 1–3: noise dominates at these n).",
          params=_BASE, what="scalar"),
    Check("estimate_matches_exact", gpu_fine_error, _nothing,
          ScalarAtMost(ERROR_MAX, name="relative RMSE (2¹⁶ photons, n = 64)"),
          "With n = 64 the estimate's noise is ≈ 1/√64 = 12.5 % (measured 0.132 at seed 7, 0.119–0.129 at "
          "seeds 1–3) and its bias (r ≈ 5 cm) under 1 %: a relative RMSE over 0.2 is a wrong ΔA, power or f_r.",
          params=_BASE, what="scalar"),
    Check("estimate_mean_equals_path_tracer", gpu_mean_difference, _nothing,
          ScalarAtMost(MEAN_MAX, name="max_c |mean L̂ / mean L_ref − 1|"),
          "Two algorithms, one integral: the photon-map picture (2¹⁶ photons, n = 50) and the path tracer "
          "(256 paths per pixel) must agree in the mean over the picture (the light's pixels aside) to 3 % "
          "(measured 0.8–1.5 % over seeds 1, 2, 3, 7: the estimate's bias at the corners, the path tracer's "
          "caustic fireflies)."
          " f_r = ρ instead of ρ/π is off by 3×.",
          params={**_BASE, "photons_log2": 16, "spp": 256}, size=(96, 72), what="scalar"),
    Check("estimate_displayed", shown_frame, estimate_frame, ImageClose(2.5 / 255, 0.03), _WHY_SHOWN,
          params={**_BASE, "view": "estimate", "render_scale": 1.0, "exposure": 1.5}, size=(48, 36)),
    Check("radius_displayed", shown_frame, radius_frame, ImageClose(2.5 / 255, 0.03), _WHY_SHOWN,
          params={**_BASE, "view": "radius", "render_scale": 1.0, "sphere": "mirror"}, size=(48, 36)),
    Check("reference_displayed", shown_frame, reference_frame, ImageClose(2.5 / 255, 0.01),
          "the reference view against pathtrace.frag's own paths on the CPU (same PCG streams, float64): "
          "equal but where float32 sends a grazing path another way (measured 0.13 % of pixels)",
          params={**_BASE, "view": "reference", "render_scale": 1.0, "spp": 4, "exposure": 0.8}, size=(32, 24)),
    Check("backdrop_displayed", shown_frame, backdrop_frame, ImageClose(2.5 / 255, 0.0),
          "the photons view's backdrop is a ray cast with flat shading: exact to 8-bit rounding away from "
          "outlines and the light (where the emitted photons are drawn)",
          params={**_BASE, "view": "photons", "show": "emitted", "photons_log2": 8}, size=(48, 36)),
)
