"""The rasterization demo's declared checks and their CPU sides.

Every GPU side (the demo's ``gpu_*`` methods, named here as strings) draws from the parameters
alone (corner positions and depths as vertex data, the line's end cells as a uniform); every CPU
side is :mod:`demos.rasterization.reference` on the same values. Images are top row first.

The displayed path: ``displayed_*`` render the demo's own frame (``render``: the cell passes, then
``magnify.frag`` with the window's uniforms) into an offset sub-view of a larger target, as the
window places its view, against :func:`.displayed.magnified` (overlays masked).
"""

from __future__ import annotations

import numpy as np

from demos.rasterization.displayed import magnified
from demos.rasterization.reference import (
    STAR_GRID,
    bresenham_mask,
    coverage,
    coverage_count,
    raster,
    supersample_coverage,
)
from demos.rasterization.scene import colors, depths, grid_size, sampling, star_values, triangles
from demos.rasterization.story import SQUARE, TIE
from viewer.check_run import CheckRun
from viewer.checks import Agreement, Check, ImageClose
from viewer.render import render_in_view

VIEW_OFFSET = (37, 11)  # where the view sits in the larger target (x, y, GL's bottom-left): x != y


def gpu_displayed(run: CheckRun) -> np.ndarray:
    """The demo's frame as the window draws it (:func:`viewer.render.render_in_view` at ``VIEW_OFFSET``),
    ``(h, w, 3)`` uint8, top row first."""
    return render_in_view(run.ctx, run.demo, run.size, VIEW_OFFSET)


def expected_displayed(run: CheckRun) -> dict[str, np.ndarray]:
    """``magnify.frag`` over the CPU cell pictures, the overlays masked."""
    return magnified(run.values, run.size)


def expected_count(run: CheckRun) -> np.ndarray:
    """How many triangles cover each cell centre, each triangle tested on its own (tie rule)."""
    return coverage_count(triangles(run.values), grid_size(run.values))


def expected_labels(run: CheckRun) -> dict[str, np.ndarray]:
    """The visible triangle per cell (depth test LESS, draw order); cells where the two triangles'
    depths are within ``DEPTH_TIE`` (along their intersection) are ignored: float32 vs float64."""
    v = run.values
    tris, deps, size = triangles(v), depths(v), grid_size(v)
    labels = coverage(tris, size, deps)
    ignore = np.zeros(labels.shape, dtype=bool)
    if len(tris) == 2:
        ra, rb = raster(tris[:1], size, deps[:1]), raster(tris[1:], size, deps[1:])
        ignore = ra.covered & rb.covered & (np.abs(ra.depth - rb.depth) < DEPTH_TIE)
    return {"image": labels, "ignore": ignore}


DEPTH_TIE = 1e-5


def expected_barycentric(run: CheckRun) -> np.ndarray:
    """``Σ_i λ_i c_i`` at every covered centre of the visible triangle, 0 elsewhere: ``(H, W, 3)``."""
    v = run.values
    r = raster(triangles(v), grid_size(v), depths(v), colors(v))
    return r.attrs["color"]


def expected_bresenham(run: CheckRun) -> np.ndarray:
    return bresenham_mask(run.values.line, grid_size(run.values))


def expected_bresenham_star(run: CheckRun) -> np.ndarray:
    return np.vstack([bresenham_mask(v.line, grid_size(v)) for v in star_values(run.values)])


def expected_supersample(run: CheckRun) -> np.ndarray:
    """Box-filter resolve of the samples of ``viewer.raster.sample_offsets``: ``(H, W)`` in [0, 1]."""
    samples, pattern = sampling(run.values)
    return supersample_coverage(triangles(run.values), grid_size(run.values), samples, pattern)


_SS = {"show_b": False, "tri_a": [[1.3, 2.2], [22.6, 6.1], [4.2, 13.4]]}

CHECKS = (
    Check("coverage_overlap", "gpu_count", expected_count, Agreement(0.9999),
          ("cells covered 0, 1 or 2 times by A and B, each drawn alone and added by blending: viewer.raster "
           "follows llvmpipe's snapping and tie rule, measured equal on all 384 cells; shifting the GPU's "
           "geometry by 1/256 cell already changes one (0.9974)"), size=(24, 16)),
    Check("tie_shared_diagonal", "gpu_count", expected_count, Agreement(0.9999),
          ("the shared edge passes through 7 pixel centres: each must be counted once; measured equal on all "
           "384 cells (count never 2, never a hole); a 1/256-cell shift fails at 0.9974"), params=TIE, size=(24, 16)),
    Check("tie_split_square", "gpu_count", expected_count, Agreement(0.9999),
          ("a square split on its diagonal, every edge through centres (horizontal, vertical, 45°): the tie "
           "rule keeps left and bottom edges (y up) and gives away right and top ones; measured equal on "
           "all 384 cells, a 1/256-cell shift fails at 0.948"), params=SQUARE, size=(24, 16)),
    Check("depth_intersecting", "gpu_labels", expected_labels, Agreement(0.9999),
          ("two intersecting triangles, depth test LESS: the visible triangle per cell; cells where the two "
           "depths are within 1e-5 (24-bit depth vs float64) would be ignored, none are here; measured "
           "equal on all 384 cells, reversed depth fails at 0.85"), size=(24, 16)),
    Check("barycentric_colours", "gpu_barycentric", expected_barycentric, ImageClose(1 / 255, 0.0),
          ("corner colours interpolated by the GPU in a float32 target vs Σ λ_i c_i in float64: the largest "
           "difference measured is 1.8e-7, far under 1/255; scaling the colour by 0.99 puts 37.5 % of "
           "the cells over it"), params={"show": "barycentric"}, size=(24, 16)),
    Check("bresenham_line", "gpu_bresenham", expected_bresenham, Agreement(1.0),
          ("the fragment shader runs the same integer midpoint loop, so the cells must be identical (exact); "
           "an off-by-one in the north-east increment fails at 0.9948"),
          params={"show_line": True}, size=(24, 16), what="mask"),
    Check("bresenham_octants", "gpu_bresenham_star", expected_bresenham_star, Agreement(1.0),
          ("28 lines from the centre: all eight octants, both axes, the diagonals and slopes ±1/2, ±2 with "
           "midpoint ties f = 0; exact, and the tie rule d < 0 instead of d <= 0 fails at 0.9975"),
          params=STAR_GRID, size=(24, 24), what="mask"),
    Check("supersample_4_grid", "gpu_supersample", expected_supersample, ImageClose(1 / 255, 0.0),
          ("one GPU pass per sample offset (multiples of 1/32 cell, so the snapped positions are the "
           "CPU's), resolved by adding 1/S in float32: measured error 0, so 1/255 is pure headroom; "
           "dropping the offset puts 8-13 % of the cells over it, a resolve weight of 1.02/S 34 %"),
          params={**_SS, "samples": "4 grid"}, size=(24, 16)),
    Check("supersample_4_rotated", "gpu_supersample", expected_supersample, ImageClose(1 / 255, 0.0),
          ("one GPU pass per sample offset (multiples of 1/32 cell, so the snapped positions are the "
           "CPU's), resolved by adding 1/S in float32: measured error 0, so 1/255 is pure headroom; "
           "dropping the offset puts 8-13 % of the cells over it, a resolve weight of 1.02/S 34 %"),
          params={**_SS, "samples": "4 rotated"}, size=(24, 16)),
    Check("supersample_16_rotated", "gpu_supersample", expected_supersample, ImageClose(1 / 255, 0.0),
          ("one GPU pass per sample offset (multiples of 1/32 cell, so the snapped positions are the "
           "CPU's), resolved by adding 1/S in float32: measured error 0, so 1/255 is pure headroom; "
           "dropping the offset puts 8-13 % of the cells over it, a resolve weight of 1.02/S 34 %"),
          params={**_SS, "samples": "16 rotated"}, size=(24, 16)),
    *(Check(f"displayed_{name}", gpu_displayed, expected_displayed, ImageClose(2 / 255, 0.0005),
            "the magnified view as the window shows it, in an offset sub-view (a dropped, added or "
            "swapped origin moves every cell): " + why, params=params, size=(400, 280))
      for name, (params, why) in {
          "coverage": ({}, "A and B in their label colours over the empty-cell checker"),
          "edge_ties": ({**SQUARE, "show": "E0"}, "E_0's sign per cell, its horizontal edge through 11 "
                        "centres, where E_0 = 0 exactly (yellow, neither inside nor outside)"),
          "edge_slanted": ({"show": "E2"}, "E_2's sign per cell along a slanted edge"),
          "barycentric": ({"show": "barycentric"}, "Σ λ_i c_i per covered cell"),
          "depth": ({"show": "depth"}, "the label colour times mix(0.12, 1.2, 1 - z_w)"),
          "supersample": ({**_SS, "samples": "4 rotated"}, "the resolved coverage as grey levels"),
          "line": ({"show_triangles": False, "show_line": True, "line_mode": "both", "grid_w": 8, "grid_h": 6,
                    "line": [[0.5, 1.5], [7.5, 4.5]]},
                   "Bresenham's inset squares and GL_LINES' frames on 8 × 6 cells of 40 px (the frames are 4 "
                   "px wide; GL_LINES' cells: Bresenham's less the last for this left-to-right shallow line, "
                   "measured on llvmpipe)"),
      }.items()),
)
