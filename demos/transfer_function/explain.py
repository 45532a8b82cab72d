"""Explain a pixel of the ray-cast view: its ray, the slab method, the macro cells the 3D-DDA walk
skipped, every sample's value, classified colour and opacity, the front-to-back recurrence and where
early ray termination stopped it, and the colour over the background.

Worked by the CPU ray caster (:class:`~demos.transfer_function.raycast.Caster`, float64) for the one
ray through the pixel's centre, with the demo's own settings, so the final colour is what the GPU's
``raycast.frag`` draws there within the checks' 3/255. Pixels under the transfer-function editor
explain nothing of the volume (the editor's value under the pointer is given instead); pixels on the
box outline are edges; at ``render_scale < 1`` the GPU pixel blends four coarser rays, so it is not
compared.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.transfer_function.editor import editor_layout
from demos.transfer_function.raycast import Caster, ray_box, sample
from demos.transfer_function.reference import (
    classify_voxels,
    over_background,
    over_front_to_back,
    transfer_function,
)
from demos.transfer_function.scene import cast_settings, effective_nodes, volume_of
from demos.transfer_function.skipping import cells_skipped, heat_max
from viewer.explain import ExplainStep, Explanation

TOLERANCE = 3 / 255  # the GPU checks' ImageClose(3/255, ...)
SHOWN = 10  # samples listed (the contributing ones first)
_CLASSIFIED: dict[str, Any] = {}  # the last pre-classified volume (one click after another reuses it)
_BOX_EDGES = [(0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7), (0, 4), (1, 5), (2, 6), (3, 7)]


def _ray(view: np.ndarray, proj: np.ndarray, size: tuple[int, int], pixel: tuple[float, float]
         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """NDC of the pixel's centre, the eye and the unit direction (as ``viewer.rays.generate_rays``)."""
    w, h = size
    ndc = np.array([2.0 * (pixel[0] + 0.5) / w - 1.0, 2.0 * ((h - 1 - pixel[1]) + 0.5) / h - 1.0])
    inv = np.linalg.inv(proj @ view)
    q = inv @ np.array([ndc[0], ndc[1], -1.0, 1.0])
    eye = np.linalg.inv(view)[:3, 3]
    d = q[:3] / q[3] - eye
    return ndc, eye, d / np.linalg.norm(d)


def _on_box_outline(mvp: np.ndarray, bmin: np.ndarray, bmax: np.ndarray, size: tuple[int, int],
                    pixel: tuple[int, int], reach: float = 2.5) -> bool:
    """True where one of the box's 12 edges (drawn over the picture) passes within ``reach`` pixels."""
    w, h = size
    corners = np.array([[(bmin, bmax)[(c >> a) & 1][a] for a in range(3)] + [1.0] for c in range(8)])
    clip = corners @ mvp.T
    if np.any(clip[:, 3] <= 1e-6):
        return True  # an edge crosses the eye plane: do not judge
    px = np.stack([(clip[:, 0] / clip[:, 3] + 1) * 0.5 * w, (1 - clip[:, 1] / clip[:, 3]) * 0.5 * h], axis=1)
    p = np.array([pixel[0] + 0.5, pixel[1] + 0.5])
    for a, b in _BOX_EDGES:
        ab = px[b] - px[a]
        t = float(np.clip(np.dot(p - px[a], ab) / max(float(np.dot(ab, ab)), 1e-12), 0.0, 1.0))
        if float(np.linalg.norm(p - (px[a] + t * ab))) < reach:
            return True
    return False


def _editor(values: Any, pixel: tuple[int, int], size: tuple[int, int], scale: float) -> Explanation | None:
    lay = editor_layout(size, scale)
    if not values.show_editor or not lay.inside(*pixel, margin=2.0):
        return None
    x, _, w, _ = lay.plot
    v = float(np.clip((pixel[0] - x) / max(w, 1.0), 0.0, 1.0))
    rgba = transfer_function(v, *effective_nodes(values))
    step = ExplainStep("the transfer function under the pointer (the editor, drawn over the volume)",
                       r"v \mapsto (r, g, b, \alpha)", {"value v (normalised)": v, "alpha(v)": rgba[3],
                                                        "colour c(v)": rgba[:3]})
    return Explanation(tuple(pixel), (step,), None, note="the transfer-function editor: no ray is explained here")


def explain_pixel(values: Any, pixel: tuple[int, int], size: tuple[int, int], camera: Any,
                  scale: float = 1.0) -> Explanation:
    """The ray casting of ``pixel`` (x, y from the view's top-left) in a view of ``size`` through ``camera``."""
    pixel = (int(pixel[0]), int(pixel[1]))
    ed = _editor(values, pixel, size, scale)
    if ed is not None:
        return ed
    w, h = size
    view, proj = camera.view(), camera.projection(w / max(h, 1))
    s = cast_settings(values)
    rs = float(values.render_scale)
    coarse = rs < 1.0 and (round(w * rs), round(h * rs)) != (w, h)
    ray_size, ray_px = size, pixel
    if coarse:  # the GPU casts fewer rays and blends them: explain the coarse ray nearest the pixel
        ray_size = (max(1, round(w * rs)), max(1, round(h * rs)))
        ray_px = (min(int((pixel[0] + 0.5) * rs), ray_size[0] - 1), min(int((pixel[1] + 0.5) * rs), ray_size[1] - 1))
    ndc, eye, d = _ray(view, proj, ray_size, ray_px)
    steps = [ExplainStep("the primary ray through the pixel's centre",
                         r"q = (P V)^{-1} (x_{ndc}, y_{ndc}, -1, 1)^T,\; \vec d = \frac{q - o}{\lVert q - o \rVert}",
                         {"NDC (x, y)": ndc, "eye o": eye, "direction d": d}
                         | ({"coarse ray (render_scale)": ray_px} if coarse else {}))]
    t0, t1 = (float(x) for x in ray_box(eye, d, s["box_min"], s["box_max"]))
    bg = np.asarray(s["background"], dtype=np.float64)
    edge = coarse or (values.show_box and _on_box_outline(proj @ view, s["box_min"], s["box_max"], size, pixel))
    slab = {"t_entry": t0, "t_exit": t1}
    if t1 <= t0:
        steps.append(ExplainStep("slab method: the ray misses the volume's box",
                                 r"t_{entry} = \max_a \min(t_a, t_b) \geq t_{exit} = \min_a \max(t_a, t_b)", slab))
        return Explanation(pixel, tuple(steps), bg, tolerance=TOLERANCE, edge=edge,
                           note="the ray misses the box: the background")
    vol = volume_of(values)
    f2b = s["compositing"] == "front_to_back"
    walk = values.skipping or values.show == "skipped_cells"
    keys = ("classification", "reconstruction", "opacity_correct", "reference_step", "shading")
    rc = Caster(vol.data, view, proj, ray_size, s["box_min"], s["box_max"], s["step"], s["opacity_nodes"],
                s["color_nodes"], *(s[k] for k in keys), _classified(vol.data, s), walk and f2b, values.macro_cell,
                rays=(eye, d[None, :]))
    n = int(rc.n[0]) if len(rc.n) else 0
    steps.append(ExplainStep("slab method: entry and exit, samples at the step midpoints",
                             r"t_k = t_{entry} + (k + \tfrac12)\,\Delta s,\quad n = \lceil (t_{exit} - t_{entry})"
                             r"/\Delta s - \tfrac12 \rceil", slab | {"step Δs": s["step"], "samples n": n}))
    if rc.walk is not None:
        steps.append(_walk_step(rc, vol.dims, values.macro_cell))
    samples, acc_c, acc_a, last = _composite(rc, n, f2b, float(s["termination"]))
    steps.append(_samples_step(samples, s["classification"]))
    steps.append(_compositing_step(samples, n, f2b, float(s["termination"]), acc_a, last))
    if values.show == "skipped_cells":
        count = int(cells_skipped(rc.walk, rc.n, np.array([last]), np.array([acc_a >= s["termination"]]))[0])
        vmax = heat_max(rc.grid.res)
        x = float(np.clip(count / vmax, 0.0, 1.0))
        value = np.clip(np.array([3 * x, 3 * x - 1, 3 * x - 2]), 0.0, 1.0) if n > 0 else bg  # the shader's heat()
        steps.append(ExplainStep("the heat map: empty macro cells this ray skipped", r"\mathrm{heat}(m / m_{max})",
                                 {"m": count, "m_max (the grid's diagonal in cells)": vmax, "RGB": value}))
        return Explanation(pixel, tuple(steps), value, tolerance=TOLERANCE, edge=edge)
    value = over_background(acc_c, np.asarray(acc_a), bg)
    steps.append(ExplainStep("over the background", r"C = C_{dst} + (1 - \alpha_{dst})\, c_{bg}",
                             {"C_dst": acc_c, "alpha_dst": acc_a, "background": bg, "RGB": value}))
    return Explanation(pixel, tuple(steps), value, tolerance=TOLERANCE, edge=edge)


def _classified(data: np.ndarray, s: dict[str, Any]) -> np.ndarray | None:
    """The pre-classified volume (:func:`classify_voxels`) for these nodes, kept while they stay."""
    if s["classification"] != "pre":
        return None
    key = (id(data), s["opacity_nodes"].tobytes(), s["color_nodes"].tobytes())
    if _CLASSIFIED.get("key") != key or _CLASSIFIED.get("data") is not data:
        _CLASSIFIED.update(key=key, data=data, rgba=classify_voxels(data, s["opacity_nodes"], s["color_nodes"]))
    return _CLASSIFIED["rgba"]


def _composite(rc: Caster, n: int, f2b: bool, termination: float
               ) -> tuple[list[dict[str, Any]], np.ndarray, float, int]:
    """Every sample of the one ray, in compositing order; the composited colour, opacity, last sample taken."""
    acc_c, acc_a, last = np.zeros(3), 0.0, -1
    out: list[dict[str, Any]] = []
    order = range(n) if f2b else range(n - 1, -1, -1)
    for k in order:
        skipped = bool(rc.skip.shape[1] and rc.skip[0, k])
        if f2b and acc_a >= termination:
            break
        t = float(rc.t0[0] + (k + 0.5) * rc.step)
        rec: dict[str, Any] = {"k": k, "t": t, "skipped": skipped}
        if not skipped:
            c, a = rc.sample(k, np.array([0]))
            tc = (rc.eye + t * rc.d[0] - rc.bmin) / (rc.bmax - rc.bmin)
            rec |= {"v": float(sample(rc.vol, tc[None], rc.reconstruction)[0]), "c": c[0], "a": float(a[0])}
            if f2b:
                cc, aa = over_front_to_back(acc_c, np.array(acc_a), c[0], a[0])
            else:
                cc, aa = (1.0 - a[0]) * acc_c + a[0] * c[0], (1.0 - a[0]) * acc_a + a[0]
            acc_c, acc_a, last = np.asarray(cc), float(aa), k
            rec["A"] = acc_a
        out.append(rec)
    return out, acc_c, acc_a, last


def _walk_step(rc: Caster, dims: tuple[int, int, int], cell: int) -> ExplainStep:
    wk = rc.walk
    valid = wk.valid[0]
    cells = wk.cell[0][valid]
    empty = wk.empty[0][valid]
    return ExplainStep(
        "empty-space skipping: the macro cells along the ray (3D-DDA, as ray_tracing's uniform grid)",
        r"t_{max,a} \mathrel{+}= \Delta t_a = s_a / |d_a|,\quad \text{empty} \iff \max_{v \in [\min, \max]}"
        r" \alpha(v) = 0",
        {"cells B³ (voxels)": f"{cell}³ over {dims[0]}×{dims[1]}×{dims[2]} voxels",
         "cells crossed": int(valid.sum()), "empty (skipped) cells": int(empty.sum()),
         "samples in empty cells": int(rc.skip[0].sum()) if rc.skip.shape[1] else 0,
         "walk (i, j, k; * = empty)": " ".join(f"{tuple(int(x) for x in c)}{'*' if e else ''}"
                                              for c, e in zip(cells[:12], empty[:12], strict=True))
         + (" …" if len(cells) > 12 else "")})


def _samples_step(samples: list[dict[str, Any]], classification: str) -> ExplainStep:
    taken = [r for r in samples if not r["skipped"]]
    shown = ([r for r in taken if r["a"] > 0] or taken)[:SHOWN]
    how = ("reconstruct the value, then classify" if classification == "post"
           else "classify the voxels, reconstruct (αc, α), c = αc/α")
    vals: dict[str, Any] = {"samples taken": len(taken),
                            "of which transparent (α = 0)": sum(r["a"] <= 0 for r in taken),
                            "skipped": sum(r["skipped"] for r in samples)}
    if shown:
        vals |= {"k": np.array([r["k"] for r in shown], float), "t_k": np.array([r["t"] for r in shown]),
                 "scalar v(t_k) (reconstructed, normalised)": np.array([r["v"] for r in shown]),
                 "opacity α (corrected)": np.array([r["a"] for r in shown]),
                 "colour c (first shown)": shown[0]["c"]}
    return ExplainStep(f"the samples ({classification}-interpolative: {how}); the first opaque ones",
                       r"\alpha' = 1 - (1 - \alpha)^{\Delta s / \Delta s_0}", vals)


def _compositing_step(samples: list[dict[str, Any]], n: int, f2b: bool, termination: float, acc_a: float,
                      last: int) -> ExplainStep:
    taken = [r for r in samples if not r["skipped"] and r["a"] > 0][:SHOWN]
    vals: dict[str, Any] = {"alpha_dst after each sample shown": np.array([r["A"] for r in taken])} if taken else {}
    if f2b:
        stopped = acc_a >= termination
        vals |= {"early ray termination": (f"stopped after sample {last} of {n} (α_dst = {acc_a:.4g} ≥ {termination:g})"
                                           if stopped else f"no: α_dst = {acc_a:.4g} < {termination:g} at the exit")}
        formula = (r"C_{dst} \leftarrow C_{dst} + (1 - \alpha_{dst})\,\alpha c,\; "
                   r"\alpha_{dst} \leftarrow \alpha_{dst} + (1 - \alpha_{dst})\,\alpha")
        return ExplainStep("front-to-back compositing with early ray termination", formula, vals)
    return ExplainStep("back-to-front compositing (every sample, from the exit towards the eye)",
                       r"C_{dst} \leftarrow (1 - \alpha)\, C_{dst} + \alpha c", vals)
