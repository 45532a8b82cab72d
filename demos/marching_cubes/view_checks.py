"""Displayed-path checks of the 3D panels: the demo's own frame (``run.render()``: the program,
uniforms and offset sub-view the window draws with) against :mod:`demos.marching_cubes.shading`
rasterising the CPU's marching-cubes triangles (or the case table's) and shading them as the
lecture's Lambert law with ambient, plus the wireframe.

The slice panel is drawn from CPU geometry by the viewer's line and dot programs; it is ignored
here (its GPU marching squares has its own ``squares_*`` checks). The box and slice outlines
drawn over the mesh are ignored; pixels next to a triangle boundary are edges (no tolerance):
the GPU's triangles are the CPU's up to float32 rounding, so a pixel-centre tie may fall either way.
"""

from __future__ import annotations

import numpy as np

from demos.marching_cubes import annotate, shading
from demos.marching_cubes.reference import (
    CAMERA,
    box_segments,
    case_triangles,
    centres,
    marching_cubes,
    sample_field,
)
from viewer.camera import OrbitCamera
from viewer.check_run import CheckRun
from viewer.checks import Check, ImageClose
from viewer.compare import edge_mask


def _segments_mask(mvp: np.ndarray, segs: np.ndarray, size: tuple[int, int], reach: float) -> np.ndarray:
    """Pixels (top row first) within ``reach`` px of the projected 3D segments ``(s, 2, 3)``."""
    w, h = size
    pts = annotate.project(mvp, segs.reshape(-1, 3), (0, 0, w, h)).reshape(-1, 2, 2)
    yy, xx = np.mgrid[0:h, 0:w] + 0.5
    p = np.stack([xx, yy], -1)[:, :, None, :]
    a, b = pts[:, 0], pts[:, 1]
    ab = b - a
    t = np.clip(((p - a) * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-12), 0, 1)
    d = np.linalg.norm(p - (a + t[..., None] * ab), axis=-1)
    return (d < reach).any(axis=-1)


def expected_frame(run: CheckRun) -> dict[str, np.ndarray]:
    """The CPU's frame: background, and each 3D panel's triangles shaded as ``mesh.frag`` does."""
    v = run.values
    w, h = run.size
    img = np.empty((h, w, 3))
    img[:] = annotate.BG
    edge = np.zeros((h, w), bool)
    ignore = np.zeros((h, w), bool)
    cam = OrbitCamera(**CAMERA)
    scale = max(h / 540, 0.25)
    for kind, (x, y, pw, ph) in annotate.panels(v.view, run.size):
        rows = slice(h - y - ph, h - y)
        cols = slice(x, x + pw)
        if kind == "squares":
            ignore[rows, cols] = True
            continue
        mvp = cam.projection(pw / ph) @ cam.view()
        if kind == "case":
            tris, wire = case_triangles(v.case), True
        else:
            n = v.resolution
            verts, t = marching_cubes(sample_field(v.field, n, centres(v)), v.iso, 2.0 / n, (-1.0, -1.0, -1.0))
            tris, wire = verts[t], bool(v.wireframe)
        view = shading.mesh_view(tris, mvp, (pw, ph), annotate.BG, wire,
                                 shading.line_px(ph, case_view=kind == "case"), (x, y))
        img[rows, cols] = view.image
        edge[rows, cols] = edge_mask(view.raster.tri_id)
        segs = box_segments()
        over = _segments_mask(mvp, segs, (pw, ph), (2.5 if kind == "case" else 2.0) * scale / 2 + 1.5)
        if kind == "case":
            from demos.marching_cubes.tables import CUBE_CORNERS

            dots = annotate.project(mvp, -1.0 + 2.0 * CUBE_CORNERS, (0, 0, pw, ph))
            yy, xx = np.mgrid[0:ph, 0:pw] + 0.5
            over |= (np.hypot(xx[..., None] - dots[:, 0], yy[..., None] - dots[:, 1]) < 11 * scale + 2).any(-1)
        else:
            s = v.slice
            plane = np.array([[-1, -1, s], [1, -1, s], [1, 1, s], [-1, 1, s], [-1, -1, s]], dtype=np.float64)
            over |= _segments_mask(mvp, np.stack([plane[:-1], plane[1:]], 1), (pw, ph), 1.5 * scale / 2 + 1.5)
        ignore[rows, cols] |= over
    return {"image": img, "edge": edge, "ignore": ignore}


def frame(run: CheckRun) -> np.ndarray:
    """The demo's frame as the window draws it (labels off), ``(h, w, 3)`` in [0, 1]."""
    return run.render().astype(np.float64) / 255.0


WHY_SHADE = ("float32 against float64 of the same flat shade: measured at most 0.5/255 (8-bit rounding) on "
             "interior pixels; 2/255 is DESIGN's interior tolerance, while k_d × 1.1 moves the brighter faces "
             "by more than that (0.9 % of the compared pixels, 9× the allowance) and min for max in N·L turns "
             "faces to ambient")
WHY_WIRE = ("the wireframe's smoothstep with fwidth as the GPU's 2 × 2 quad differences: measured at most "
            "0.5/255 on interior pixels, so 1/255 (twice the 8-bit rounding) is held; a wire 10 % wider or a "
            "wire colour 0.008 off moves more than 0.2 % of the pixels by more than that. Pixels on triangle "
            "boundaries are held to it too (measured ≤ 0.5/255 there: the wire is drawn on them; the CPU "
            "rasteriser's tie rule is llvmpipe's); 0.2 % leaves room for another driver's ties")

VIEW_CHECKS: tuple[Check, ...] = (
    Check("view_split_metaballs", frame, expected_frame, ImageClose(tol=2 / 255, max_fraction=0.001), WHY_SHADE,
          params={"view": "split"}, size=(320, 160)),
    Check("view_wireframe_torus", frame, expected_frame, ImageClose(tol=1 / 255, max_fraction=0.002, edge_tol=1 / 255),
          WHY_WIRE + "; the mesh panel is the right half of the split view (an offset sub-view)",
          params={"view": "split", "field": "torus", "resolution": 8, "wireframe": True, "slice": 0.13},
          size=(480, 400)),
    Check("view_case_7", frame, expected_frame, ImageClose(tol=1 / 255, max_fraction=0.002, edge_tol=1 / 255), WHY_WIRE,
          params={"view": "case", "case": 7}, size=(256, 256)),
)
