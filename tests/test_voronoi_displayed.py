"""The voronoi view's displayed pixels on the CPU (demos/voronoi/displayed.py) and "explain this
pixel" (demos/voronoi/explain.py)."""

from __future__ import annotations

import numpy as np

from demos.voronoi import DEMO
from demos.voronoi import displayed as dp
from demos.voronoi.explain import explain_pixel
from demos.voronoi.reference import build_state, pixel_centres, site_set
from demos.voronoi.scene import view_layout


def test_domain_point_is_the_reference_pixel_centre():
    """A square at the view's origin maps pixels exactly as voronoi.pixel_centres does."""
    sq = (0, 0, 64, 64)
    centres = pixel_centres((64, 64))
    for x, y in ((0, 0), (5, 17), (63, 63)):
        assert np.allclose(dp.domain_point((x, y), sq), centres[y, x], atol=0, rtol=0)
    assert np.allclose(dp.to_pixels(dp.domain_point((5, 17), sq), sq), (5.5, 17.5))


def test_nearest_two_takes_the_lowest_index_on_an_exact_tie():
    sites = np.array([[0.25, 0.5], [0.75, 0.5], [0.5, 0.9]])
    i, d1, d2 = dp.nearest_two(sites, np.array([[0.5, 0.5], [0.7, 0.5]]))
    assert i.tolist() == [0, 1]
    assert np.allclose(d1, [0.0625, 0.0025]) and np.allclose(d2, [0.0625, 0.2])


def test_smoothstep_is_glsls():
    x = np.array([-1.0, 0.0, 0.175, 0.35, 2.0])
    assert np.allclose(dp.smoothstep(0.0, 0.35, x), [0.0, 0.0, 0.5, 1.0, 1.0])


def test_overlays_cover_sites_and_edges_but_not_cell_interiors():
    values = DEMO.schema.defaults()
    st = build_state(site_set(values))
    square, _ = view_layout((480, 320))
    ov = dp.overlays(values, st, square)
    site_px = dp.to_pixels(st.kept_points, square)
    assert dp.covered(ov, site_px[:, 0], site_px[:, 1]).all()
    mid = dp.to_pixels(st.points[st.tri.triangles[:, :2]].mean(axis=1), square)  # on a Delaunay edge
    assert dp.covered(ov, mid[:, 0], mid[:, 1]).all()
    out = dp.displayed_square(values, (480, 320))
    x, y, s, _ = square
    shown = ~out["ignore"][y:y + s, x:x + s]
    assert 0.2 < shown.mean() < 0.9  # most of the square is compared, the overlays are not


def test_shade_darkens_away_from_the_site():
    values = DEMO.schema.defaults()
    st = build_state(site_set(values))
    c = dp.cell_colour(st, values, np.array([0, 0]), np.array([0.0, 1.0]))
    assert np.allclose(c[0], dp.stored_colours(st)[0])
    assert np.allclose(c[1], dp.stored_colours(st)[0] * (1 - dp.SHADE))
    dark = dp.cell_colour(st, _with(values, show_cells=False), np.array(0), np.array(0.0))
    assert np.allclose(dark, (0.13, 0.14, 0.17))


def _with(values, **kw):
    v = values.copy()
    v.update(kw)
    return v


def test_explain_names_the_nearest_site_and_its_runner_up():
    values = DEMO.schema.defaults()
    st = build_state(site_set(values))
    square, _ = view_layout((480, 320))
    e = explain_pixel(values, (240, 160), (480, 320))
    region = next(s for s in e.steps if s.label.startswith("the Voronoi region"))
    p = dp.domain_point((240, 160), square)
    d = np.linalg.norm(st.kept_points - p, axis=1)
    assert region.values["nearest site i"] == int(np.argmin(d))
    assert region.values["runner-up j"] == int(np.argsort(d)[1])
    bis = next(s for s in e.steps if "bisector" in s.label)
    assert bis.values["delta (site units)"] > 0  # p is on s_i's side of the bisector
    assert e.value is not None and np.all((0 <= e.value) & (e.value <= 1))


def test_explain_outside_the_square_has_a_note_and_steps():
    e = explain_pixel(DEMO.schema.defaults(), (2, 2), (480, 320))
    assert e.value is None and e.steps and e.note
    e = explain_pixel(DEMO.schema.defaults(), (400, 160), (480, 320))
    assert e.value is None and "plots" in e.steps[0].label
