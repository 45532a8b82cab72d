"""Explain a pixel of the brdf demo: the lecture's computation for it, worked by the CPU reference.

- lobe view, left: the camera ray meets the lobe mesh (each vertex the direction ωo pushed out to
  ``f_r(ωo, ωi) / f_max``); the value ``f_r`` at the hit (interpolated as the rasteriser does, and
  exactly), its colour on the ramp, and the headlight shading ``0.35 + 0.65 |N·V|``. The polar
  slice and the graph: the pixel's ``(θo, f_r)`` coordinates against the curve (plots: no value);
- radiance view: the ray meets the sphere; under the sun ``L_o = f_r(ωo, ωi) E cos θi``; under the
  sky the shader's estimator ``(1/N) Σ L f_r cos θi / p`` with the *same* seeds (the PCG streams of
  ``shaders/brdf/random.glsl`` reproduced in numpy), so the value is the GPU's own estimate, not
  only its expectation ``L ρ(ωo)`` (also shown);
- area view: the floor point, the exact irradiance of the unoccluded light and the K×K point-light
  sum (numbers only: the Monte Carlo estimators are compared statistically by the checks).

Final values are the displayed colours: ``srgb(clamp(L_o × exposure))``.
"""

from __future__ import annotations

import numpy as np

from demos.brdf import reference as ref
from demos.brdf import scene
from demos.brdf.light_views import _grid, _scaled
from demos.brdf.lobe_view import (
    LOBE_RES,
    PANEL,
    graph_plot_rect,
    graph_top,
    hemisphere_mesh,
    lobe_layout,
    local_to_world,
    polar_plot_rect,
)
from demos.brdf.overlay import text_px
from viewer.explain import ExplainStep, Explanation
from viewer.rays import moller_trumbore

RAMP = (np.array([0.16, 0.22, 0.55]), np.array([0.95, 0.45, 0.18]), np.array([1.0, 0.93, 0.5]))  # lobe.frag


def srgb(c: np.ndarray) -> np.ndarray:
    """The sRGB encoding of ``display.frag`` (clamped to [0, 1])."""
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c > 0.0031308, 1.055 * c ** (1 / 2.4) - 0.055, 12.92 * c)


def ramp(t: float) -> np.ndarray:
    """``lobe.frag``'s colour ramp of ``f / f_max``: dark blue → orange → yellow."""
    a, b, c = RAMP
    t = float(np.clip(t, 0.0, 1.0))
    return a + (b - a) * 2 * t if t < 0.5 else b + (c - b) * (2 * t - 1)


def _in(rect: tuple[int, int, int, int], g: np.ndarray) -> bool:
    return rect[0] <= g[0] < rect[0] + rect[2] and rect[1] <= g[1] < rect[1] + rect[3]


def _ray(inv: np.ndarray, ndc: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    a = inv @ np.r_[ndc, -1.0, 1.0]
    b = inv @ np.r_[ndc, 1.0, 1.0]
    o = a[:3] / a[3]
    d = b[:3] / b[3] - o
    return o, d / np.linalg.norm(d)


def explain_pixel(values, pixel: tuple[int, int], size: tuple[int, int], camera, scale: float = 1.0) -> Explanation:
    """The computation for ``pixel`` (x, y from the view's top-left) of a view of ``size``."""
    w, h = size
    g = np.array([pixel[0] + 0.5, h - pixel[1] - 0.5])  # the fragment's centre, GL's y up
    m = ref.material(values.material, values.kd, values.ks, values.n)
    rect = (0, 0, w, h)
    if values.view == "lobe":
        return _lobe(values, m, tuple(pixel), g, rect, camera, scale)
    if values.view == "radiance":
        return _radiance(values, m, tuple(pixel), g, rect, camera)
    return _area(values, m, tuple(pixel), g, rect, camera)


# --- the lobe view -----------------------------------------------------------------------------------

def _lobe_hit(m, wi: np.ndarray, mvp: np.ndarray, ndc: np.ndarray):
    dirs, tris = hemisphere_mesh(*LOBE_RES)
    f = ref.evaluate(m, dirs, wi[None])
    fmax = float(f.max()) if f.size and f.max() > 0 else 1.0
    world = local_to_world(dirs * (f / fmax)[:, None])
    o, d = _ray(np.linalg.inv(mvp), ndc)
    p0, p1, p2 = world[tris[:, 0]], world[tris[:, 1]], world[tris[:, 2]]
    t, b1, b2, _ = moller_trumbore(o, d, p0, p1, p2)
    ok = np.isfinite(t) & (t > 0) & (b1 >= 0) & (b2 >= 0) & (b1 + b2 <= 1)
    if not ok.any():
        return None, fmax
    k = int(np.argmin(np.where(ok, t, np.inf)))
    return (o, d, float(t[k]), float(b1[k]), float(b2[k]), tris[k], f, world, dirs), fmax


def _lobe(values, m, pixel, g, rect, camera, scale: float) -> Explanation:
    left, top, bottom = lobe_layout(rect)
    wi = ref.direction(values.theta_i, values.phi_i)
    steps = [ExplainStep("the light's direction ωi (local frame, z = N)", r"\omega_i = (\sin\theta_i\cos\phi_i,\;"
                         r"\sin\theta_i\sin\phi_i,\;\cos\theta_i)", {"θi, φi (°)": (values.theta_i, values.phi_i),
                                                                       "ωi": wi})]
    if _in(top, g) or _in(bottom, g):
        return _slice(values, m, pixel, g, top, bottom, wi, steps, text_px(rect[3], scale))
    if m["type"] == "mirror":
        steps.append(ExplainStep("a perfect mirror: f_r is a delta along R(ωi), no finite lobe to draw",
                                 r"f_r = k_s\,\delta(\omega_o - R(\omega_i)) / \cos\theta_i",
                                 {"R(ωi)": ref.mirror_direction(wi)}))
        return Explanation(pixel, tuple(steps), None, note="the mirror has no lobe: only the reference lines")
    mvp = camera.projection(left[2] / max(left[3], 1)) @ camera.view()
    ndc = np.array([(g[0] - left[0]) / left[2] * 2 - 1, (g[1] - left[1]) / left[3] * 2 - 1])
    hit, fmax = _lobe_hit(m, wi, mvp, ndc)
    steps.append(ExplainStep("the lobe: each direction ωo pushed out to radius f_r(ωo, ωi) / f_max",
                             r"p(\omega_o) = \omega_o\, f_r(\omega_o, \omega_i) / f_{max}", {"f_max (sr⁻¹)": fmax}))
    if hit is None:
        dist = _line_distance(g, _lobe_lines(m, wi, mvp, left))
        steps.append(ExplainStep("the camera ray through the pixel misses the lobe: the panel, unless a reference "
                                 "line (N, ωi, R(ωi), the unit rings) passes", r"r(t) = o + t\,d",
                                 {"nearest line (px)": dist}))
        return Explanation(pixel, tuple(steps), np.asarray(PANEL), edge=dist < _reach(left),
                           note="no lobe here: the panel and its reference lines")
    o, d, t, b1, b2, tri, f, world, dirs = hit
    lam = np.array([1 - b1 - b2, b1, b2])
    x = o + t * d
    f_interp = float(lam @ f[tri])
    wo = lam @ dirs[tri]
    wo = wo / np.linalg.norm(wo)
    steps.append(ExplainStep("the camera ray meets the lobe mesh (Möller–Trumbore)",
                             r"o + t\,d = (1 - b_1 - b_2)\,p_0 + b_1 p_1 + b_2 p_2",
                             {"o": o, "d": d, "t, b1, b2": (t, b1, b2), "hit": x}))
    steps.append(ExplainStep("f_r there: interpolated between the vertices (what is drawn) and exact at ωo",
                             r"f = \sum_j \lambda_j f_r(\omega_{o,j}, \omega_i)",
                             {"ωo": wo, "f (interpolated)": f_interp,
                              "f_r(ωo, ωi) exact": float(ref.evaluate(m, wo[None], wi[None])[0])}))
    e1, e2 = world[tri[1]] - world[tri[0]], world[tri[2]] - world[tri[0]]
    n = np.cross(e1, e2)
    n = n / max(np.linalg.norm(n), 1e-300)
    v = np.asarray(camera.eye, dtype=float) - x
    v = v / np.linalg.norm(v)
    shade = 0.35 + 0.65 * abs(float(n @ v))
    colour = ramp(f_interp / fmax) * shade
    steps.append(ExplainStep("colour: the ramp of f / f_max, lit by a headlight on the facet normal",
                             r"c = \mathrm{ramp}(f / f_{max})\,(0.35 + 0.65\,|N\cdot V|)",
                             {"f / f_max": f_interp / fmax, "N (facet)": n, "V": v, "shade": shade, "RGB": colour}))
    edge = False
    for dx, dy in ((1.5, 0), (-1.5, 0), (0, 1.5), (0, -1.5)):
        nd = ndc + np.array([dx / left[2] * 2, dy / left[3] * 2])
        if _lobe_hit(m, wi, mvp, nd)[0] is None:
            edge = True  # the lobe's silhouette
            break
    return Explanation(pixel, tuple(steps), colour, edge=edge)


def _slice(values, m, pixel, g, top, bottom, wi, steps, px: int) -> Explanation:
    phi = np.radians(values.phi_i)
    if _in(top, g):
        plot = polar_plot_rect(top, px)
        u = (g[0] - plot[0]) / plot[2] * 2 - 1
        v = (g[1] - plot[1]) / plot[3]
        theta = float(np.degrees(np.arctan2(u, v)))
        radius = float(np.hypot(u, v))
        where = "the polar slice: θo is the angle from N, the radius f_r / f_max"
    else:
        plot = graph_plot_rect(bottom, px)
        theta = -90 + (g[0] - plot[0]) / plot[2] * 180
        radius = None
        where = "the graph: θo across, f_r up"
    t = np.radians(theta)
    wo = np.array([-np.sin(t) * np.cos(phi), -np.sin(t) * np.sin(phi), np.cos(t)])
    f = float(ref.evaluate(m, wo[None], wi[None])[0]) if abs(theta) <= 90 else 0.0
    fs = ref.evaluate(m, _slice_dirs(phi), np.broadcast_to(wi, (361, 3)))
    fmax = float(fs.max()) if fs.max() > 0 else 1.0
    vals = {"θo (°)": theta, "ωo (plane of incidence)": wo, "f_r(ωo, ωi) (sr⁻¹)": f}
    if radius is not None:
        vals["the pixel's radius × f_max"] = radius * fmax
    else:
        _, topv = graph_top(fmax if fmax > 0 else 1.0)
        vals["the pixel's height (sr⁻¹)"] = (g[1] - plot[1]) / plot[3] * topv
    steps.append(ExplainStep(where, r"f_r(\omega_o, \omega_i),\; \omega_o = (-\sin\theta_o\cos\phi_i,\;"
                             r"-\sin\theta_o\sin\phi_i,\;\cos\theta_o)", vals))
    lines = _polar_lines(fs, fmax, values.theta_i, m, plot) if radius is not None else \
        _graph_lines(fs, fmax, values.theta_i, m, plot)
    dist = _line_distance(g, lines)
    panel = top if radius is not None else bottom
    inside = panel[0] + 2 <= g[0] < panel[0] + panel[2] - 2 and panel[1] + 2 <= g[1] < panel[1] + panel[3] - 2
    border = min(g[0] - panel[0], panel[0] + panel[2] - g[0], g[1] - panel[1], panel[1] + panel[3] - g[1])
    steps.append(ExplainStep("what the pixel shows: the curve f_r(θo), the grid, the light's and the mirror "
                             "direction's lines, else the panel", "", {"nearest line (px)": dist}))
    value = np.asarray(PANEL) if inside else np.asarray(ref.BACKGROUND)
    return Explanation(pixel, tuple(steps), value, edge=dist < _reach(panel) or border < 3.5,
                       note="a plot of f_r: its curve and grid are lines over the panel")


def _reach(rect) -> float:
    """How far from a line's centre a pixel may be covered (the widest line, 5 px, times ThickLines' scale)."""
    return 3.0 * float(np.clip(rect[3] / 540, 0.35, 2.0)) + 2.5


def _line_distance(g: np.ndarray, polylines: list[np.ndarray]) -> float:
    """The distance in pixels from ``g`` to the nearest of the polylines ``(k, 2)`` (GL pixels)."""
    best = np.inf
    for pts in polylines:
        a, b = pts[:-1], pts[1:]
        ab = b - a
        t = np.clip(np.sum((g - a) * ab, 1) / np.maximum(np.sum(ab * ab, 1), 1e-12), 0, 1)
        best = min(best, float(np.min(np.linalg.norm(g - a - t[:, None] * ab, axis=1))))
    return best


def _to_px(mvp: np.ndarray, pts: np.ndarray, rect) -> np.ndarray:
    pts = np.asarray(pts, dtype=float)
    c = np.c_[pts, np.zeros((len(pts), 3 - pts.shape[1])), np.ones(len(pts))] @ mvp.T
    c = c[c[:, 3] > 1e-9]
    return np.stack([rect[0] + (c[:, 0] / c[:, 3] + 1) / 2 * rect[2],
                     rect[1] + (c[:, 1] / c[:, 3] + 1) / 2 * rect[3]], 1)


def _lobe_lines(m, wi, mvp, rect) -> list[np.ndarray]:
    """The 3D panel's reference lines as ``LobeView._lobe`` draws them, in GL pixels."""
    ring = np.array([[np.cos(a), 0, np.sin(a)] for a in np.linspace(0, 2 * np.pi, 97)])
    wiw, rw = local_to_world(wi) * 1.35, local_to_world(ref.mirror_direction(wi)) * 1.35
    lines = [ring, ring * 0.5, np.array([[-1, 0, 0], [1, 0, 0]]), np.array([[0, 0, -1], [0, 0, 1]]),
             np.array([[0, 0, 0], [0, 1.3, 0]]), np.array([wiw, [0, 0, 0]]), np.array([[0, 0, 0], rw])]
    return [_to_px(mvp, ln, rect) for ln in lines]


def _ortho(l: float, r: float, b: float, t: float) -> np.ndarray:
    from viewer.draw import ortho_2d

    return np.asarray(ortho_2d(l, r, b, t), dtype=float)


def _polar_lines(fs, fmax, theta_i, m, plot) -> list[np.ndarray]:
    """The polar plot's arcs, spokes, light and mirror lines and the curve (``LobeView._polar``), GL pixels."""
    mvp = _ortho(-1.0, 1.0, 0.0, 1.0)
    a = np.radians(np.linspace(-90, 90, 91))
    arc = np.stack([np.sin(a), np.cos(a)], 1)
    lines = [arc * r for r in (0.25, 0.5, 0.75, 1.0)]
    lines += [np.array([[0, 0], [np.sin(t), np.cos(t)]]) for t in np.radians(np.arange(-90, 91, 30))]
    tl, tr = np.radians(-theta_i), np.radians(theta_i)
    lines += [np.array([[np.sin(tl), np.cos(tl)], [0, 0]]), np.array([[0, 0], [np.sin(tr), np.cos(tr)]])]
    if m["type"] != "mirror":
        t = np.radians(np.linspace(-90.0, 90.0, 361))
        lines.append(np.stack([fs / fmax * np.sin(t), fs / fmax * np.cos(t)], 1))
    return [_to_px(mvp, ln, plot) for ln in lines]


def _graph_lines(fs, fmax, theta_i, m, plot) -> list[np.ndarray]:
    """The graph's grid, axes, light and mirror lines and the curve (``LobeView._graph``), GL pixels."""
    step, top = graph_top(fmax)
    mvp = _ortho(-90, 90, 0, top)
    lines = [np.array([[d, 0], [d, top]]) for d in range(-90, 91, 30)]
    lines += [np.array([[-90, v], [90, v]]) for v in np.arange(0, top + step / 2, step)]
    lines += [np.array([[-90, top], [-90, 0], [90, 0]]), np.array([[-theta_i, 0], [-theta_i, top]]),
              np.array([[theta_i, 0], [theta_i, top]])]
    if m["type"] != "mirror":
        lines.append(np.stack([np.linspace(-90.0, 90.0, 361), fs], 1))
    return [_to_px(mvp, ln, plot) for ln in lines]


def _slice_dirs(phi: float) -> np.ndarray:
    t = np.radians(np.linspace(-90.0, 90.0, 361))
    return np.stack([-np.sin(t) * np.cos(phi), -np.sin(t) * np.sin(phi), np.cos(t)], 1)


# --- the radiance and area views -----------------------------------------------------------------------

def _texel(cell, g, scale: float) -> tuple[tuple[int, int], tuple[int, int]]:
    """The estimate's texel (GL's x, y) the display's NEAREST lookup reads at ``g``, and the estimate's size."""
    es = _scaled(cell, scale)
    tx = min(int(np.floor((g[0] - cell[0]) / cell[2] * es[0])), es[0] - 1)
    ty = min(int(np.floor((g[1] - cell[1]) / cell[3] * es[1])), es[1] - 1)
    return (tx, ty), es


def _texel_ray(camera, es, texel) -> tuple[np.ndarray, np.ndarray]:
    inv = np.linalg.inv(scene.view_projection(camera, es))
    ndc = (np.array(texel) + 0.5) / np.array(es) * 2 - 1
    return _ray(inv, ndc)


def _radiance(values, m, pixel, g, rect, camera) -> Explanation:
    sky = values.light == "sky"
    cells = _grid(rect, 2 if sky else 1, 1, 2)
    if not _in(cells[0], g):
        note = "the standard error's heat map (scaled to its 99th percentile)" if sky and _in(cells[1], g) \
            else "the gap between the views"
        cell = cells[1] if sky and _in(cells[1], g) else None
        steps = [ExplainStep("outside the radiance picture", "", {"view": note})]
        if cell is not None:
            steps += _sphere_steps(values, m, cell, g, camera)[0]
        return Explanation(pixel, tuple(steps), None, note=note)
    steps, value, edge = _sphere_steps(values, m, cells[0], g, camera)
    if value is not None:
        lum = value
        value = srgb(np.full(3, lum * values.exposure))
        steps.append(ExplainStep("the displayed colour: exposure, clipped, sRGB", r"c = \mathrm{sRGB}(\min(1, "
                                 r"L_o \cdot \mathrm{exposure}))", {"L_o × exposure": lum * values.exposure,
                                                                    "RGB": value}))
    else:
        value = np.asarray(ref.BACKGROUND)
    return Explanation(pixel, tuple(steps), value, edge=edge or _near_sun_arrow(values, cells[0], g, camera))


def _sphere_steps(values, m, cell, g, camera) -> tuple[list[ExplainStep], float | None, bool]:
    texel, es = _texel(cell, g, values.render_scale)
    o, d = _texel_ray(camera, es, texel)
    steps = [ExplainStep("the texel the view shows and its camera ray (through its centre)",
                         r"q = (P V)^{-1} (x_{ndc}, y_{ndc}, \pm 1, 1)", {"texel (x, y)": texel, "o": o, "d": d})]
    t, disc = scene.hit_sphere(o[None], d[None], scene.SPHERE_CENTRE, scene.SPHERE_RADIUS)
    edge = abs(float(disc[0])) < 0.02
    if not np.isfinite(t[0]):
        steps.append(ExplainStep("the ray misses the sphere: the background", "", {}))
        return steps, None, edge
    x = o + t[0] * d
    n = (x - np.asarray(scene.SPHERE_CENTRE)) / scene.SPHERE_RADIUS
    wo = scene.to_local(-d[None], n[None])[0]
    steps.append(ExplainStep("the ray meets the sphere: the point, its normal, ωo in the local frame",
                             r"|o + t d - c| = R,\; N = (p - c)/R", {"t": float(t[0]), "p": x, "N": n, "ωo": wo}))
    if values.light == "sun":
        wi = scene.to_local(scene.sun_direction(values.theta_i, values.phi_i)[None], n[None])[0]
        f = float(ref.evaluate(m, wo[None], wi[None])[0])
        lo = f * values.sun_e * max(float(wi[2]), 0.0)
        steps.append(ExplainStep("the rendering equation under a distant sun", r"L_o = f_r(\omega_o, \omega_i)\, "
                                 r"E \cos\theta_i", {"ωi": wi, "f_r (sr⁻¹)": f, "E": values.sun_e,
                                                     "cos θi": max(float(wi[2]), 0.0), "L_o": lo}))
        return steps, lo, edge
    state = ref.seed_state(texel, values.seed)
    u = ref.stream_uniforms(state, 2 * values.spp).reshape(-1, 2)
    wis, weight = ref.sample_weight(m, wo[None], u)
    samples = values.sky * weight
    lo = float(samples.mean())
    var = float(samples.var(ddof=1)) if len(samples) > 1 else 0.0
    steps.append(ExplainStep("ωi sampled from the BRDF (the shader's PCG stream for this texel and seed)",
                             r"\omega_{i,k} \sim p(\omega_i \mid \omega_o),\; w_k = f_r \cos\theta_i / p",
                             {"first ωi": wis[0], "first weights w_k": weight[:4], "N": values.spp}))
    steps.append(ExplainStep("the Monte Carlo estimate of the reflection integral and its standard error",
                             r"L_o \approx \frac{1}{N} \sum_k L\, w_k,\quad \sigma = \sqrt{\mathrm{Var}/N}",
                             {"L_o": lo, "standard error": np.sqrt(var / values.spp),
                              "expectation L ρ(ωo)": float(ref.reflected_radiance_sky(m, wo[None], values.sky)[0])}))
    return steps, lo, edge


def _near_sun_arrow(values, cell, g, camera) -> bool:
    if values.light != "sun":
        return False
    mvp = camera.projection(cell[2] / max(cell[3], 1)) @ camera.view()
    s = scene.sun_direction(values.theta_i, values.phi_i)
    a = np.asarray(scene.SPHERE_CENTRE) + scene.SPHERE_RADIUS * 1.05 * s
    ends = []
    for p in (a, a + 0.7 * s):
        c = mvp @ np.r_[p, 1.0]
        ends.append(np.array([cell[0] + (c[0] / c[3] + 1) / 2 * cell[2], cell[1] + (c[1] / c[3] + 1) / 2 * cell[3]]))
    ab = ends[1] - ends[0]
    t = float(np.clip(np.dot(g - ends[0], ab) / max(float(ab @ ab), 1e-12), 0, 1))
    return float(np.linalg.norm(g - ends[0] - t * ab)) < 3.0 * float(np.clip(cell[3] / 540, 0.35, 2.0)) + 2


def _area(values, m, pixel, g, rect, camera) -> Explanation:
    cells = _grid(rect, 2, 2, 2)
    which = next((i for i, c in enumerate(cells) if _in(c, g)), None)
    if which is None:
        return Explanation(pixel, (ExplainStep("between the views", "", {}),), None, note="the gap between the views")
    cell = cells[which]
    side = "left" if which in (0, 2) else "right"
    est = getattr(values, side)
    texel, es = _texel(cell, g, values.render_scale)
    o, d = _texel_ray(camera, es, texel)
    steps = [ExplainStep(f"the {side} estimator ({est}): the texel and its camera ray", r"r(t) = o + t\,d",
                         {"texel (x, y)": texel, "o": o, "d": d})]
    t = -o[1] / d[1] if d[1] != 0 else -1.0
    p = o + t * d
    if t <= 0 or max(abs(p[0]), abs(p[2])) > scene.FLOOR_HALF:
        steps.append(ExplainStep("the ray misses the floor", "", {}))
        return Explanation(pixel, tuple(steps), None, note="not the floor: the light, the ball or the background")
    n = np.array([[0.0, 1.0, 0.0]])
    c = (scene.LIGHT_CENTRE[0], float(values.light_height), scene.LIGHT_CENTRE[2])
    if values.shape == "square":
        exact = scene.square_irradiance(p[None], n, scene.square_corners(c, values.light_size), values.le)
    else:
        exact = scene.sphere_irradiance(p[None], n, c, values.light_size, values.le)
    sums = scene.point_light_sum(p[None], n, values.shape, c, values.light_size, values.le, values.k)
    steps.append(ExplainStep("the floor point and the area light's irradiance (unoccluded)",
                             r"E = \int_A L_e \frac{\cos\theta\,\cos\theta_l}{|q - p|^2}\,dA \approx "
                             r"\sum_{K^2} L_e \frac{A}{K^2} \frac{\cos\theta\cos\theta_l}{|q_j - p|^2}",
                             {"p": p, "E exact": float(exact[0]), f"E by {values.k}×{values.k} point lights":
                              float(sums[0]), "k_d/π E (Lambert)": values.kd / np.pi * float(exact[0])}))
    note = "a Monte Carlo estimate with the ball's shadow: the checks compare it statistically"
    return Explanation(pixel, tuple(steps), None, note=note)
