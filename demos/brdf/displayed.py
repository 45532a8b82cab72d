"""The radiance view's frame as the window shows it, computed on the CPU (for the displayed-path checks).

Each sub-view is what ``display.frag`` makes of ``radiance.frag``'s estimate, texel for pixel at
``render_scale = 1``: the sphere's ``L_o`` (the sun's ``f_r E cos θi``, or the sky's Monte Carlo
estimate with the shader's own PCG streams, :func:`reference.seed_state`), exposed and sRGB-encoded,
the background where the ray misses; beside it under the sky, each pixel's standard error
``√(Var/N)`` through the heat ramp up to its 99th percentile. The sun's arrow and the silhouette are
left out (``ignore``).
"""

from __future__ import annotations

import numpy as np

from demos.brdf import reference as ref
from demos.brdf import scene
from demos.brdf.light_views import _grid, heat
from demos.brdf.reference import CAMERA_DEFAULTS
from viewer.camera import OrbitCamera
from viewer.check_run import CheckRun


def srgb(c: np.ndarray) -> np.ndarray:
    """``display.frag``'s encoding (clamped to [0, 1])."""
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c > 0.0031308, 1.055 * c ** (1 / 2.4) - 0.055, 12.92 * c)


def sky_estimate(m: ref.Material, wo: np.ndarray, texels: np.ndarray, spp: int, seed: int, sky: float
                 ) -> tuple[np.ndarray, np.ndarray]:
    """``radiance.frag``'s sky estimate at covered texels (GL's x, y) ``(m, 2)`` with local ``wo (m, 3)``:
    the mean of ``L f cos θi / p`` over the shader's ``spp`` samples and the variance of one sample."""
    s = ref.seed_state((texels[:, 0], texels[:, 1]), seed)
    u = np.empty((len(texels), 2 * spp))
    for k in range(2 * spp):
        s = ref.pcg(s)
        u[:, k] = (s >> np.uint32(8)).astype(np.float64) / 16777216.0
    _, w = ref.sample_weight(m, np.repeat(wo, spp, axis=0), u.reshape(-1, 2))
    w = sky * w.reshape(len(texels), spp)
    mean = w.mean(axis=1)
    var = w.var(axis=1, ddof=1) if spp > 1 else np.zeros(len(texels))
    return mean, np.where(var <= 1e-6 * mean * mean, 0.0, var)


def radiance_frame(values, camera, size: tuple[int, int]) -> dict:
    """The radiance view's frame ``(h, w, 3)`` in [0, 1] (top row first) and its ``ignore`` mask."""
    w, h = size
    v = values
    m = ref.material(v.material, v.kd, v.ks, v.n)
    sky = v.light == "sky"
    out = np.broadcast_to(np.asarray(ref.BACKGROUND, dtype=float), (h, w, 3)).copy()
    ignore = np.zeros((h, w), dtype=bool)
    cells = _grid((0, 0, w, h), 2 if sky else 1, 1, 2)
    x, y, cw, ch = cells[0]
    hits = scene.sphere_hits(camera, (cw, ch))
    cov = hits["covered"]
    lo = np.zeros(int(cov.sum()))
    var = np.zeros(int(cov.sum()))
    if sky:
        rows, cols = np.nonzero(cov)
        texels = np.stack([cols, ch - 1 - rows], 1)
        lo, var = sky_estimate(m, hits["wo"], texels, v.spp, v.seed, v.sky)
    else:
        lo = scene.sun_radiance(m, hits, scene.sun_direction(v.theta_i, v.phi_i), v.sun_e)
    cell = out[h - y - ch:h - y, x:x + cw]
    cell[cov] = srgb(lo * v.exposure)[:, None]
    ignore[h - y - ch:h - y, x:x + cw] = hits["edge"] | (_near_arrow(v, camera, (cw, ch)) if not sky else False)
    if sky:
        x, y, cw, ch = cells[1]
        se = np.sqrt(var / v.spp)
        vmax = float(np.percentile(se, 99)) if se.size else 1.0
        vmax = vmax if vmax > 0 else 1.0
        cell = out[h - y - ch:h - y, x:x + cw]
        cell[cov] = heat(se / vmax)
        ignore[h - y - ch:h - y, x:x + cw] = hits["edge"]
    return {"image": out, "ignore": ignore}


def _near_arrow(v, camera, size: tuple[int, int]) -> np.ndarray:
    """Pixels of a view ``size`` within reach of the sun's arrow (``LightViews.draw_radiance``)."""
    w, h = size
    mvp = camera.projection(w / max(h, 1)) @ camera.view()
    s = scene.sun_direction(v.theta_i, v.phi_i)
    a = np.asarray(scene.SPHERE_CENTRE) + scene.SPHERE_RADIUS * 1.05 * s
    ends = []
    for p in (a, a + 0.7 * s):
        c = mvp @ np.r_[p, 1.0]
        ends.append(np.array([(c[0] / c[3] + 1) / 2 * w, (1 - c[1] / c[3]) / 2 * h]))
    yy, xx = np.mgrid[0:h, 0:w] + 0.5
    g = np.stack([xx, yy], -1)
    ab = ends[1] - ends[0]
    t = np.clip(((g - ends[0]) @ ab) / max(float(ab @ ab), 1e-12), 0, 1)
    dist = np.linalg.norm(g - ends[0] - t[..., None] * ab, axis=-1)
    return dist < 3.0 * float(np.clip(h / 540, 0.35, 2.0)) + 2.5


def shown_frame(run: CheckRun) -> np.ndarray:
    """The window's frame without labels, RGB in [0, 1] (a check's GPU side)."""
    return run.render().astype(np.float64) / 255.0


def cpu_frame(run: CheckRun) -> dict:
    """:func:`radiance_frame` for a check's values and size, seen by the default camera."""
    return radiance_frame(run.values, OrbitCamera(**CAMERA_DEFAULTS), run.size)


def lobe_frame(run: CheckRun) -> dict:
    """The lobe view at a grid of pixels as the inspector explains them (:mod:`demos.brdf.explain`: the
    ray meets the displaced mesh, the ramp of f / f_max, the headlight); the rest ``ignore``."""
    from demos.brdf.explain import explain_pixel

    w, h = run.size
    out = np.zeros((h, w, 3))
    ignore = np.ones((h, w), dtype=bool)
    for y in range(1, h, 3):
        for x in range(1, w, 3):
            e = explain_pixel(run.values, (x, y), run.size, OrbitCamera(**CAMERA_DEFAULTS))
            if e.value is not None and not e.edge:
                out[y, x], ignore[y, x] = e.value, False
    return {"image": out, "ignore": ignore}


def area_classes(run: CheckRun) -> np.ndarray:
    """The area view's float pass (left estimator) as what each pixel shows: channel 0 the light's own
    radiance where it is seen (else 0), channel 1 the coverage ``b`` (1 lit surface, 0.75 light, 0 none)."""
    est = run.demo.area_estimate(run.values, OrbitCamera(**CAMERA_DEFAULTS), run.size, run.values.left)
    return np.stack([np.where(est[..., 2] == 0.75, est[..., 0], 0.0), est[..., 2]], -1)


def cpu_area_classes(run: CheckRun) -> dict:
    """The same by ray casting (``area.frag``'s first half): the floor, the ball, the square light's
    underside (L_e) or top (0.1 L_e), nearest first; outlines ignored."""
    from viewer.compare import edge_mask

    v = run.values
    o, d = scene.camera_rays(OrbitCamera(**CAMERA_DEFAULTS), run.size)
    with np.errstate(divide="ignore", invalid="ignore"):
        tf = -o[..., 1] / d[..., 1]
        pf = o + tf[..., None] * d
        floor = (tf > 0) & (np.abs(pf[..., 0]) <= scene.FLOOR_HALF) & (np.abs(pf[..., 2]) <= scene.FLOOR_HALF)
        tb, _ = scene.hit_sphere(o, d, scene.BALL[:3], scene.BALL[3])
        tl = (v.light_height - o[..., 1]) / d[..., 1]
        q = o + tl[..., None] * d
        light = (tl > 0) & (np.abs(q[..., 0]) <= v.light_size / 2) & (np.abs(q[..., 2]) <= v.light_size / 2)
    t = np.stack([np.where(floor, tf, np.inf), np.where(np.isfinite(tb) & v.occluder, tb, np.inf),
                  np.where(light, tl, np.inf)], -1)
    what = np.where(np.isfinite(t.min(-1)), np.argmin(t, -1) + 1, 0)  # 1 floor, 2 ball, 3 light
    le = np.where(what == 3, np.where(d[..., 1] > 0, v.le, 0.1 * v.le), 0.0)
    cover = np.choose(what, [0.0, 1.0, 1.0, 0.75])
    return {"image": np.stack([le, cover], -1), "ignore": edge_mask(what, 1)}
