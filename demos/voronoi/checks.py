"""The voronoi demo's declared GPU-vs-CPU checks: the nearest-site label per pixel.

GPU side: ``gpu_labels`` (the demo's fragment shader ``shaders/voronoi/labels.frag``, the same
``nearest.glsl`` the cells are drawn with) into an integer target. CPU side: the distinct sites'
nearest-site labels in float64 (:func:`demos.voronoi.reference.nearest_sites`), with the
near-tie pixels masked.

The displayed path: ``displayed_*`` render the demo's own frame (``render``, the cells program
with the window's uniforms) into an offset sub-view of a larger target, as the window places
its view, and compare the site square's cell colours with :func:`.displayed.displayed_square`
(the overlays and cell borders masked).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.voronoi.displayed import displayed_square, nearest_two
from demos.voronoi.reference import TIE_EPS, nearest_sites, pixel_centres, site_set, triangulate
from viewer.check_run import CheckRun
from viewer.checks import Agreement, Check, ImageClose
from viewer.render import render_in_view

VIEW_OFFSET = (37, 11)  # where the view sits in the larger target (x, y, GL's bottom-left): x != y


def expected_labels(run: CheckRun) -> dict[str, np.ndarray]:
    """CPU labels (nearest distinct site, float64) with the near-tie pixels to ignore:
    ``gap = d2 - d1 < TIE_EPS``."""
    tri = triangulate(site_set(run.values))
    labels, gap = nearest_sites(tri.points[tri.kept], run.size)
    return {"image": labels, "ignore": gap < TIE_EPS}


def lowest_index_labels(run: CheckRun) -> dict[str, np.ndarray]:
    """CPU labels by brute force, ``argmin`` taking the lowest index on an exact tie (float64
    distance gap exactly 0), as the shader's strict ``<`` does; near ties that are not exact ignored."""
    tri = triangulate(site_set(run.values))
    _, gap = nearest_sites(tri.points[tri.kept], run.size)
    i, _, _ = nearest_two(tri.points[tri.kept], pixel_centres(run.size))
    return {"image": i.astype(np.int64), "ignore": (gap < TIE_EPS) & (gap > 0)}


def gpu_displayed(run: CheckRun) -> np.ndarray:
    """The demo's frame as the window draws it (:func:`viewer.render.render_in_view` at ``VIEW_OFFSET``),
    ``(h, w, 3)`` uint8, top row first."""
    return render_in_view(run.ctx, run.demo, run.size, VIEW_OFFSET)


def expected_displayed(run: CheckRun) -> dict[str, np.ndarray]:
    """The site square's cell colours (CPU), overlays and borders ignored."""
    return displayed_square(run.values, run.size)


CHECK_CASES: dict[str, tuple[dict[str, Any], tuple[int, int]]] = {
    "random": ({"layout": "random", "n": 60, "seed": 3}, (256, 256)),
    "grid_ties": ({"layout": "grid", "n": 16}, (126, 126)),
    "clusters": ({"layout": "clusters", "n": 90, "seed": 5}, (256, 256)),
    "wide_random": ({"layout": "random", "n": 40, "seed": 11}, (240, 135)),
    "custom": ({"layout": "custom"}, (200, 200)),
    "duplicates": ({"layout": "duplicates", "n": 40, "seed": 2}, (160, 160)),
}

_TIE = ("float32 sites and pixel centres put each shader distance within ~2e-7 of float64, so pixels "
        "whose two nearest sites differ by < 1e-5 in distance (1/400 px here) may go either way and are "
        "ignored; ")
WHY = {
    "random": _TIE + "60 uniform sites: 12 of 65 536 pixels ignored, 0 of the rest differ (gaps down to "
              "2.6e-7 agreed); one skipped site or a wrong metric moves whole cells (~1.7 % each), far "
              "beyond the 0.1 % allowed",
    "grid_ties": _TIE + "a 4×4 lattice at (i+½)/4 on 126 px puts the bisectors x, y = ¼, ¾ exactly on pixel "
                 "centres (31.5/126 = 0.25 in float32 too): 500 exact ties (3.1 %) where the shader's "
                 "lowest index and the k-d tree's pick disagree — all 500 differ without the mask, none "
                 "with it",
    "clusters": _TIE + "90 sites in tight clusters (cells a few pixels wide): 18 pixels (0.03 %) ignored, "
                "0 differ",
    "wide_random": _TIE + "a 240×135 target maps the unit square anisotropically on both sides, so "
                   "swapped width and height would move every border; 6 pixels ignored, 0 differ",
    "custom": _TIE + "the default hand-placed sites (0.08, 0.2, ... not representable): 9 pixels with "
              "float64 gaps ≤ 1e-16 that the k-d tree breaks differently are among the 26 ignored; 0 "
              "differ outside",
    "duplicates": _TIE + "a quarter of the sites repeat earlier ones exactly and are left out on both "
                  "sides (a duplicate's whole cell is a tie, so masking could not fix it): 1 pixel "
                  "ignored, 0 differ",
}

CHECKS: tuple[Check, ...] = tuple(
    Check(f"labels_{name}", "gpu_labels", expected_labels, Agreement(0.999), WHY[name],
          params=params, size=size, what="labels")
    for name, (params, size) in CHECK_CASES.items()
)

_DISPLAYED = ("the 8-bit cell colours times a float32 shade factor round to within 0.5/255 of the "
              "float64 reference, so 1.5/255 leaves room for the shader's rounding and none for a wrong "
              "cell, colour channel or shade; ")
DISPLAYED_CASES: dict[str, tuple[dict[str, Any], tuple[int, int], str]] = {
    "few": ({"layout": "random", "n": 5, "seed": 7, "show": "voronoi", "show_plots": False}, (300, 220),
            "5 sites leave pixels up to 0.35 from their site, where the shading darkens by the full "
            "u_shade = 0.12 (a 10 % error in it is 3/255); the offset view (37, 11) moves every cell "
            "if the sub-view origin is dropped, added or swapped"),
    "default": ({"show_plots": False}, (320, 240),
                "the default view (24 sites, triangulation, smallest-angle tint) in the offset view"),
}
CHECKS = (
    *CHECKS,
    Check("labels_grid_lowest_index", "gpu_labels", lowest_index_labels, Agreement(0.999),
          "the 4×4 lattice on 126 px puts 500 pixel centres exactly on bisectors in float32 and "
          "float64 alike: the shader's strict '<' gives them to the lowest site index, as argmin "
          "does; near (not exact) ties are ignored as in the other label checks",
          params=CHECK_CASES["grid_ties"][0], size=CHECK_CASES["grid_ties"][1], what="labels"),
    *(Check(f"displayed_{name}", gpu_displayed, expected_displayed, ImageClose(1.5 / 255, 0.0005),
            _DISPLAYED + why, params=params, size=size, what="image")
      for name, (params, size, why) in DISPLAYED_CASES.items()),
)
