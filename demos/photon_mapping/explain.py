"""Explain a pixel of the photon-mapping views: the lecture's radiance estimate for it.

Estimate view: the texel the display's ``texelFetch`` reads, the diffuse points its camera ray
reaches through the specular sphere (Fresnel weights), and at each point

    L(x) = L_direct(x) + L_caustic(x) + L_global(x),   L_map(x) ≈ Σ_{p ≤ n} (ρ/π) ΔΦ_p / (π r²)

with r the distance to the n-th nearest photon of that map (the k-d tree's search over the GPU's
photons), worked point by point with :func:`reference.radiance_estimate`; the direct part by the
same seeded shadow rays as the picture (:func:`estimate.direct_light` over the picture's points, in
its order). Radius view: that r through the colour ramp. The photons and the path-traced reference
views are explained by numbers only (points drawn over the scene; the reference is the GPU's own
Monte Carlo, checked statistically).
"""

from __future__ import annotations

import numpy as np

from demos.photon_mapping import estimate as est
from demos.photon_mapping import reference as ref
from demos.photon_mapping import scene
from demos.photon_mapping.views import RAMP
from viewer.explain import ExplainStep, Explanation

ESTIMATE = r"L(x) \approx \sum_{p \le n} \frac{\rho}{\pi} \frac{\Delta\Phi_p}{\pi r^2}"


def texel_of(area, g: np.ndarray, size: tuple[int, int]) -> tuple[int, int]:
    """``display.frag``: the texel (x, row from the top) shown at fragment ``g`` of ``area``."""
    f = (np.floor(g - np.array(area[:2])) + 0.5) / np.array(area[2:])
    x, y = np.clip((f * np.array(size)).astype(int), 0, np.array(size) - 1)
    return int(x), int(size[1] - 1 - y)


def explain_pixel(demo, pixel: tuple[int, int], size: tuple[int, int], camera,
                  areas: dict[str, tuple[int, int, int, int]]) -> Explanation:
    """``pixel`` (x, y from the view's top-left) of a view of ``size`` whose panels fill ``areas``."""
    v = demo.values
    g = np.array([pixel[0] + 0.5, size[1] - pixel[1] - 0.5])
    name = next((n for n, a in areas.items() if a[0] <= g[0] < a[0] + a[2] and a[1] <= g[1] < a[1] + a[3]), None)
    if name is None:
        return Explanation(tuple(pixel), (ExplainStep("a title or a margin", "", {}),), None,
                           note="no picture here: a panel's title")
    area = areas[name]
    if name == "photons":
        recs = demo.records()
        stored = int(np.isin(np.rint(recs[:, :, 3]), (ref.GLOBAL, ref.CAUSTIC)).sum())
        return Explanation(tuple(pixel), (ExplainStep("the photons: each stored hit drawn as a point, coloured by "
                                                      "its power", r"\Delta\Phi_p = \Phi / N \cdot \prod \rho",
                                                      {"N emitted": len(recs), "stored in the maps": stored,
                                                       "Φ / N (W)": v.power / len(recs)}),),
                           None, note="points over the scene: their colours are the photons' powers")
    if name == "reference":
        return Explanation(tuple(pixel), (ExplainStep("the GPU's path-traced reference (next-event estimation)",
                                                      r"L \approx \frac{1}{N} \sum_k P(\bar p^{(k)})",
                                                      {"N (spp)": v.spp, "seed": v.seed}),),
                           None, note="a Monte Carlo reference, compared with the estimate statistically")
    tsize = demo._scaled(area)
    col, row = texel_of(area, g, tsize)
    view, proj = camera.view(), camera.projection(tsize[0] / max(tsize[1], 1))
    le = scene.light_radiance(v.power)
    vis = est.visible_points(view, proj, tsize, le, v.sphere == "glass", v.objects)
    idx = row * tsize[0] + col
    rows = np.flatnonzero(vis.pixel == idx)
    steps = [ExplainStep("the texel shown and what its camera ray reaches (through the sphere: Fresnel weights)",
                         r"L = L_e + \sum_x w_x\, L(x)", {"texel (x, y from top)": (col, row), "traced size": tsize,
                                                          "diffuse points x": len(rows),
                                                          "L_e seen": float(vis.emitted[idx])})]
    maps = demo.maps()
    parts = {"full": ("caustic", "global"), "all": ("all",), "global": ("global",), "caustic": ("caustic",)}[v.mode]
    direct = np.zeros((len(rows), 3))
    if v.mode == "full" and len(vis.pixel):
        direct = est.direct_light(vis.point, vis.normal, vis.rho, le, spheres=v.objects)[rows]
    total = np.full(3, float(vis.emitted[idx]))
    radius = 0.0
    for j, k in enumerate(rows):
        x, rho = vis.point[k:k + 1], vis.rho[k:k + 1]
        vals = {"x": x[0], "weight w": float(vis.weight[k]), "ρ": rho[0]}
        lx = direct[j].copy()
        if v.mode == "full":
            vals["L_direct (16 shadow rays)"] = direct[j]
        for part in parts:
            tree, pw = maps[part]
            n = v.n_caustic if part == "caustic" else v.n
            if tree is None:
                vals[f"{part} map"] = "empty"
                continue
            lr, r = ref.radiance_estimate(tree, pw, x, rho, n)
            idx_n, _ = ref.knn(tree, x, int(min(max(n, 1), tree.size)))
            vals[f"{part} map: n, r (m)"] = (int(idx_n.shape[1]), float(r[0]))
            vals[f"{part} map: Σ ΔΦ_p (W)"] = pw[idx_n[0]].sum(axis=0)
            vals[f"L_{part}"] = lr[0]
            lx += lr[0]
            if part == parts[-1] and j == 0:
                radius = float(r[0])
        total += vis.weight[k] * lx
        if j < 4:
            steps.append(ExplainStep(f"point {j + 1}: the radiance estimate over the nearest photons", ESTIMATE, vals))
    if name == "radius":
        image = demo.estimate(tsize, camera)
        hi = est.radius_range(image.radius)
        steps.append(ExplainStep("the search radius r of the directly seen point, through the colour ramp",
                                 r"c = \mathrm{ramp}(r / r_{max})", {"r (m)": radius, "r_max (m)": hi}))
        value = est.ramp_colour(min(radius / max(hi, 1e-12), 1.0), RAMP) if radius > 0 else np.asarray(scene.BACKGROUND)
        return Explanation(tuple(pixel), tuple(steps), value)
    value = est.srgb(total * v.exposure)
    steps.append(ExplainStep("the displayed colour: exposure, clip, sRGB",
                             r"c = \mathrm{sRGB}(\min(1,\ \mathrm{exposure}\cdot L))", {"L": total, "RGB": value}))
    return Explanation(tuple(pixel), tuple(steps), value)
