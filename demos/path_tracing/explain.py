"""Explain a pixel of the path tracer: the estimator for it, with the shader's own random numbers.

The CPU reproduces the GLSL streams (``shaders/path_tracing/random.glsl``: PCG per pixel, seed and
sample index, so a sample does not depend on how passes were batched) and traces the same paths
with the reference :class:`~demos.path_tracing.reference.Tracer` in float64. So the value is the
GPU's own estimate ``L ≈ (1/N) Σ_k P(p̄^{(k)})`` (not only its expectation): the texels the display
blends (bilinear upscaling of a trace at ``render_scale``), each the mean of its N paths, then
exposure and sRGB. A path can only part from the GPU's where float32 and float64 round a decision
(a hit on a shared edge, the roulette's ``ξ < q``) differently; that is rare, and the
tolerance stays the 8-bit display's. Path 0 of the nearest texel is shown vertex by vertex.
"""

from __future__ import annotations

import itertools

import numpy as np

from demos.path_tracing import reference as ref
from demos.path_tracing.scene import build_scene
from demos.path_tracing.views import SLOTS, layout
from viewer.explain import ExplainStep, Explanation

KINDS = {0: "Lambert", 1: "mirror", 2: "glossy"}


def srgb(c: np.ndarray) -> np.ndarray:
    """``display.frag``'s encoding (clamped to [0, 1])."""
    c = np.clip(np.asarray(c, dtype=np.float64), 0.0, 1.0)
    return np.where(c > 0.0031308, 1.055 * c ** (1 / 2.4) - 0.055, 12.92 * c)


def texel_weights(rect, g: np.ndarray, size: tuple[int, int]) -> list[tuple[tuple[int, int], float]]:
    """The texels (GL's x, y) a LINEAR, clamp-to-edge lookup reads at fragment ``g`` of ``rect``, with weights."""
    s = (g - np.array(rect[:2])) / np.array(rect[2:]) * np.array(size) - 0.5
    i0 = np.floor(s).astype(int)
    f = s - i0
    out: dict[tuple[int, int], float] = {}
    for dx, wx in ((0, 1 - f[0]), (1, f[0])):
        for dy, wy in ((0, 1 - f[1]), (1, f[1])):
            if wx * wy <= 0:
                continue
            key = (int(np.clip(i0[0] + dx, 0, size[0] - 1)), int(np.clip(i0[1] + dy, 0, size[1] - 1)))
            out[key] = out.get(key, 0.0) + float(wx * wy)
    return list(out.items())


def trace_texel(tracer: ref.Tracer, params: dict, camera, size: tuple[int, int], texel: tuple[int, int], spp: int,
                seed: int, record: list | None = None) -> np.ndarray:
    """The ``spp`` paths of one texel as ``trace.frag`` draws them: ``(spp, 3, 3)`` parts (emitted, direct,
    indirect) of each path's radiance."""
    return ref.same_seed_paths(tracer, params, camera, size, np.array([texel[0]]), np.array([texel[1]]), spp, seed,
                               record)


def explain_pixel(values, pixel: tuple[int, int], size: tuple[int, int], camera) -> Explanation:
    """The computation for ``pixel`` (x, y from the view's top-left) of a view of ``size``."""
    w, h = size
    g = np.array([pixel[0] + 0.5, h - pixel[1] - 0.5])
    found = [(s, r) for s, r in zip(SLOTS[values.view], layout(values.view, (0, 0, w, h)), strict=True)
             if r[0] <= g[0] < r[0] + r[2] and r[1] <= g[1] < r[1] + r[3]]
    slot, rect = found[0]
    est = slot.estimator or values.estimator
    tsize = (max(1, round(rect[2] * values.render_scale)), max(1, round(rect[3] * values.render_scale)))
    params = {k: values[k] for k in ref.DEFAULTS}
    params["estimator"] = est
    tracer = ref.Tracer(build_scene(params))
    lo, hi = slot.window
    mask = np.array([lo <= 1 <= hi, lo <= 2 <= hi, hi >= 3])
    texels = texel_weights(rect, g, tsize)
    steps = [ExplainStep("the sub-view and the texels its smooth upscaling blends (bilinear)",
                         r"c = \sum_j w_j\, \bar L_j", {"view": slot.title or "the image", "estimator": est,
                                                         "path lengths counted": (lo, min(hi, 99)),
                                                         "traced size": tsize, "texels (x, y)": [t for t, _ in texels],
                                                         "weights w_j": np.array([wt for _, wt in texels])})]
    means, record = [], []
    nearest = max(texels, key=lambda t: t[1])[0]
    for texel, _ in texels:
        parts = trace_texel(tracer, params, camera, tsize, texel, values.spp, values.seed,
                            record if texel == nearest else None)
        total = parts[:, mask].sum(axis=1)
        means.append(total.mean(axis=0))
        if texel == nearest:
            steps += _path_steps(tracer, record, parts[0], camera, values)
            se = total.std(axis=0, ddof=1) / np.sqrt(len(total)) if len(total) > 1 else np.zeros(3)
            steps.append(ExplainStep(f"texel {texel}: the estimator over its N paths (the shader's seeds)",
                                     r"\bar L = \frac{1}{N} \sum_{k=1}^{N} P(\bar p^{(k)}),\quad "
                                     r"\sigma = \sqrt{\mathrm{Var}/N}",
                                     {"N": values.spp, "L̄ (RGB)": means[-1], "standard error": se,
                                      "emitted P(p̄1)": parts[:, 0].mean(axis=0),
                                      "direct P(p̄2)": parts[:, 1].mean(axis=0),
                                      "indirect Σ P(p̄i)": parts[:, 2].mean(axis=0)}))
    blended = sum(wt * m for (_, wt), m in zip(texels, means, strict=True))
    value = srgb(blended * values.exposure)
    steps.append(ExplainStep("the displayed colour: blend, exposure, clip, sRGB",
                             r"c = \mathrm{sRGB}\big(\min(1,\ \mathrm{exposure} \sum_j w_j \bar L_j)\big)",
                             {"L (blended)": blended, "exposure": values.exposure, "RGB": value}))
    overlays = _overlays(record, camera, rect, h)
    return Explanation(tuple(pixel), tuple(steps), value, overlays=overlays)


def _path_steps(tracer: ref.Tracer, record: list, parts0: np.ndarray, camera, values) -> list[ExplainStep]:
    """Path 0 of the nearest texel, vertex by vertex: where it hit, the material, β, what it added."""
    if not record:
        return [ExplainStep("path 0 leaves the box without a hit", r"r(t) = o + t\,d", {"P": parts0.sum(axis=0)})]
    out = [ExplainStep("path 0 of that texel: the camera ray, then one BSDF-sampled ray per bounce",
                       r"\beta_{k+1} = \beta_k \frac{f(x_k, \omega_o, \omega_i) |\cos\theta_i|}{p(\omega_i)}",
                       {"camera": np.asarray(camera.eye, dtype=float), "vertices": len(record)})]
    for k, v in enumerate(record[:6]):
        kind = int(tracer.s["kind"][v["material"]])
        vals = {"x": v["x"], "material": f"{v['material']} ({KINDS.get(kind, kind)})", "β": v["beta"]}
        if np.any(v["emitted"] > 0):
            vals["β L_e w (MIS weight)"] = v["emitted"]
            vals["w"] = v["mis weight"]
        if np.any(v["nee"] > 0):
            vals["next event: β f L_e cos θ / p_ω · w"] = v["nee"]
        out.append(ExplainStep(f"vertex {k + 1}", "", vals))
    out.append(ExplainStep("path 0's contribution by length: emitted, direct, indirect",
                           r"L = P(\bar p_1) + P(\bar p_2) + \sum_{i \ge 3} P(\bar p_i)",
                           {"P(p̄1)": parts0[0], "P(p̄2)": parts0[1], "Σ P(p̄i), i ≥ 3": parts0[2]}))
    return out


def _overlays(record: list, camera, rect, h: int) -> tuple:
    """Path 0's vertices and segments in view pixels (projected with the sub-view's camera)."""
    if not record:
        return ()
    mvp = camera.projection(rect[2] / max(rect[3], 1)) @ camera.view()
    pts = []
    for v in record:
        c = mvp @ np.r_[v["x"], 1.0]
        if c[3] <= 1e-9:
            return ()
        pts.append((float(rect[0] + (c[0] / c[3] + 1) / 2 * rect[2]),
                    float(h - (rect[1] + (c[1] / c[3] + 1) / 2 * rect[3]))))
    out = [("point", p) for p in pts]
    out += [("segment", (a, b)) for a, b in itertools.pairwise(pts)]
    return tuple(out)
