"""The bidirectional demo: the numpy BDPT against exact answers (furnace, MIS weights summing to 1, the
strategies summing to the image), the GPU passes, and every check seen to fail for a planted bias."""

from __future__ import annotations

import numpy as np
import pytest

import demos.bidirectional.checks as bd_checks
import demos.bidirectional.reference as ref
from demos.bidirectional import DEFAULTS, DEMO, mis_weights, path_pdfs, strategies, trace_bdpt
from demos.bidirectional.views import Slot
from viewer.check_run import run_check
from viewer.light_transport import MIRROR, TRAY_GAP, SceneTracer, build_room, cornell_room, triangle_texture_data
from viewer.render import instantiate, render_image

BY_NAME = {c.name: c for c in DEMO.checks}


@pytest.fixture(autouse=True)
def fresh_cpu_cache():
    bd_checks._cpu.cache_clear()
    yield
    bd_checks._cpu.cache_clear()


def test_the_upturned_light_faces_the_ceiling():
    down, up = cornell_room("ceiling"), cornell_room("up", light_drop=0.08)
    for scene, sign in ((down, -1), (up, 1)):
        c = scene["corners"][scene["emitters"]]
        n = np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])
        assert (np.sign(n[:, 1]) == sign).all()
        assert scene["areas"].sum() == pytest.approx(0.130 * 0.105)
    assert up["corners"][up["emitters"]][..., 1].max() == pytest.approx(0.5488 - 0.08)
    assert triangle_texture_data(up).shape == (32, 4, 4)


def test_the_caustic_light_faces_a_mirror_tray_under_it():
    room = build_room({"scene": "caustic", "light_drop": 0.08})
    light = room["corners"][room["emitters"]]
    assert (np.cross(light[:, 1] - light[:, 0], light[:, 2] - light[:, 0])[:, 1] < 0).all()  # facing down
    tray = np.flatnonzero(room["kind"][room["material"]] == MIRROR)
    assert len(tray) == 2 and room["groups"][-1].tolist() == [32, 2]
    c = room["corners"][tray]
    assert c[..., 1] == pytest.approx(0.5488 - 0.08 - TRAY_GAP)
    assert (np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])[:, 1] > 0).all()  # facing the light
    assert len(build_room({"scene": "indirect"})["corners"]) == 32  # the other rooms unchanged


def test_mis_weights_skip_connections_on_a_mirror():
    """x_1 a mirror on a path of k = 4: strategies 1 and 2 connect on it (p = 0); 0 and 3 share its delta."""
    tr, xp, xn, xm = _fixed_path(4)
    pl, pe = path_pdfs(tr, xp, xn, xm)
    delta = np.array([[False, True, False, False]])
    for heuristic in ("power", "balance", "uniform"):
        w = mis_weights(pl, pe, 4, heuristic, delta)[0]
        assert w[1] == w[2] == 0 and w.sum() == pytest.approx(1.0) and w[0] > 0 and w[3] > 0
    assert mis_weights(pl, pe, 1, "power", delta)[0].tolist() == [1.0, 0.0]  # the path tracer: s = 0 alone


def test_strategies_are_every_s_with_two_camera_vertices():
    st = strategies(4)
    assert len(st) == 10 and st[0] == (0, 2) and st[-1] == (3, 2)
    assert all(t >= 2 and s + t - 1 <= 4 for s, t in st)


_WALL_POINTS = (  # (a point from u in [0,1)², the wall's inward normal): floor, back, green (x = 0), red
    (lambda u: (0.05 + 0.45 * u[0], 0.0, 0.05 + 0.45 * u[1]), (0.0, 1.0, 0.0)),
    (lambda u: (0.05 + 0.45 * u[0], 0.05 + 0.4 * u[1], 0.5592), (0.0, 0.0, -1.0)),
    (lambda u: (0.0, 0.05 + 0.4 * u[0], 0.05 + 0.45 * u[1]), (1.0, 0.0, 0.0)),
    (lambda u: (0.5496, 0.05 + 0.4 * u[0], 0.05 + 0.45 * u[1]), (-1.0, 0.0, 0.0)),
)


def _fixed_path(k: int, seed: int = 3) -> tuple[SceneTracer, np.ndarray, np.ndarray, np.ndarray]:
    """One path of k vertices in the Cornell box: x_0 on the light, then the floor and walls in turn, the eye."""
    tr = SceneTracer(build_room({"scene": "cornell"}))
    rng = np.random.default_rng(seed)
    y, ny, _ = tr.sample_emitter(rng.random((1, 3)))
    pts, normals = [y[0]], [ny[0]]
    for j in range(1, k):
        point, normal = _WALL_POINTS[(j - 1) % len(_WALL_POINTS)]
        pts.append(np.array(point(rng.random(2))))
        normals.append(np.array(normal))
    xp = np.array([*pts, np.array([0.278, 0.273, -0.8])])[None]
    return tr, xp, np.array(normals)[None], np.zeros((1, k), dtype=np.int64)


@pytest.mark.parametrize("heuristic", ["power", "balance", "uniform"])
@pytest.mark.parametrize("k", [1, 2, 3, 5])
def test_mis_weights_of_a_fixed_path_sum_to_one(heuristic, k):
    tr, xp, xn, xm = _fixed_path(k)
    pl, pe = path_pdfs(tr, xp, xn, xm)
    assert (pl > 0).all() and (pe > 0).all()
    w = mis_weights(pl, pe, k, heuristic)
    assert w.shape == (1, k) and w.sum() == pytest.approx(1.0) and (w >= 0).all()
    assert mis_weights(pl, pe, 1, heuristic).sum() == pytest.approx(1.0)  # the path tracer's two


def test_two_vertex_power_heuristic_is_nee_against_bsdf_sampling():
    """k = 2 (direct light at x_1): p_0 = p_E(x_0) (a BSDF ray hits the light), p_1 = p_L(x_0) = 1/A."""
    tr, xp, xn, xm = _fixed_path(2)
    pl, pe = path_pdfs(tr, xp, xn, xm)
    d = xp[0, 0] - xp[0, 1]
    r2 = d @ d
    cos_light, cos_floor = abs(xn[0, 0] @ d) / np.sqrt(r2), d[1] / np.sqrt(r2)
    assert pe[0, 0] == pytest.approx(cos_floor / np.pi * cos_light / r2)
    assert pl[0, 0] == pytest.approx(1 / tr.area)
    w = mis_weights(pl, pe, 1, "power")[0]
    assert w[1] == pytest.approx(pl[0, 0] ** 2 / (pl[0, 0] ** 2 + pe[0, 0] ** 2))


@pytest.mark.parametrize("estimator", ["bdpt", "path"])
def test_cpu_furnace_is_one_minus_half_to_the_k(estimator):
    r = trace_bdpt({"scene": "furnace", "max_length": 5, "estimator": estimator}, (4, 4), 32, 5)
    assert r["image"].mean() == pytest.approx(1 - 0.5 ** 5, abs=0.02)


def test_cpu_strategies_sum_to_the_image_and_bdpt_means_the_path_tracer():
    p = {"scene": "indirect", "max_length": 4, "light_drop": 0.2}
    b = trace_bdpt(p, (8, 8), 48, 7)
    np.testing.assert_allclose(sum(b["strategies"].values()), b["image"], rtol=1e-9, atol=1e-12)
    assert set(b["strategies"]) == set(strategies(4))
    pt = trace_bdpt({**p, "estimator": "path"}, (8, 8), 48, 8)
    assert set(pt["strategies"]) == {st for st in strategies(4) if st[0] <= 1}
    se = np.sqrt((b["var"] / 48).sum() + (pt["var"] / 48).sum()) / b["var"].size
    assert abs(b["image"].mean() - pt["image"].mean()) < 4 * se


def test_defaults_match_the_schema():
    v = DEMO.schema.defaults()
    for k, value in DEFAULTS.items():
        assert v[k] == value, k


# --- the GPU -------------------------------------------------------------------------------------------

def test_passes_do_not_change_the_estimate(ctx, shaders):
    """Sample k of a pixel has its own stream: whole passes (as many samples as llvmpipe's loop limit lets
    one invocation hold) and the window's one-sample bands give the same image — a pass that ran past the
    limit would be cut short and differ."""
    inst = instantiate(ctx, DEMO, shaders)
    try:
        demo = inst.demo
        v = demo.values.with_(spp=12, scene="furnace", max_length=8)
        whole = demo.gpu_estimate(v, (12, 8))["image"].copy()
        acc = demo.slots["image"]
        acc.reset(acc.size, "again")
        for _ in range(12):
            demo.estimate(v, demo.new_camera(), (12, 8), Slot("image", ""), progressive=True, budget=1.0)
        assert acc.count == 12 and np.isfinite(whole).all()
        np.testing.assert_allclose(acc.read()["image"], whole, rtol=1e-4, atol=1e-5)
    finally:
        inst.release()


def test_equal_time_gives_the_path_tracer_n_times_the_fixed_ratio(ctx, shaders):
    """Headless (no clock): N_path = round(N · TIME_RATIO), BDPT N; at equal samples both N."""
    from demos.bidirectional.demo import TIME_RATIO

    inst = instantiate(ctx, DEMO, shaders)
    try:
        demo = inst.demo
        for at, n_path in (("time", round(4 * TIME_RATIO)), ("samples", 4)):
            demo.values = demo.values.with_(view="compare", compare_at=at, spp=4, scene="furnace", max_length=2)
            render_image(ctx, demo, (48, 24))
            assert (demo.slots["path"].count, demo.slots["bdpt"].count) == (n_path, 4)
            assert demo.time_ratio(False) == (TIME_RATIO, False)
        demo.slots["bdpt"].seconds, demo.slots["path"].seconds = 3.0, 1.0  # as the window would have timed
        r, measured = demo.time_ratio(True)
        assert measured and r == pytest.approx(3.0 * demo.slots["path"].traced / demo.slots["bdpt"].traced)
    finally:
        inst.release()


def test_every_check_passes(ctx, shaders):
    for c in DEMO.checks:
        r = run_check(ctx, DEMO, c, shaders)
        assert r.passed and not r.error, (c.name, r.value, r.error)


def _run(ctx, lib, names, tmp_path=None):
    return {n: run_check(ctx, DEMO, BY_NAME[n], lib, artifacts=tmp_path) for n in names}


def _fails(results):
    for name, r in results.items():
        assert not r.passed and not r.error, (name, r.value, r.error)


def test_mis_without_its_power_fails_the_checks(ctx, broken_shaders, tmp_path):
    """The power dropped for the strategies with more light vertices (p_i/p_s instead of its square): the
    weights no longer sum to 1 — biased; the strategy cells still sum to the image."""
    lib = broken_shaders.edit("bidirectional/bdpt.frag", ": pow(up, b);", ": up;")
    results = _run(ctx, lib, ("mean_vs_cpu", "strategies_vs_cpu", "strategies_sum"), tmp_path / "art")
    assert results.pop("strategies_sum").passed
    _fails(results)
    assert results["mean_vs_cpu"].artifacts


def test_connection_without_its_cosine_fails_the_checks(ctx, broken_shaders):
    """G = cos θ_y / d² (cos θ_z dropped) in the s ≥ 2 connections: the weighted sum no longer equals the
    unweighted NEE strategy of the same length, nor the CPU."""
    lib = broken_shaders.edit("bidirectional/bdpt.frag", "fy * (cos_y * cos_z / d2)", "fy * (cos_y / d2)")
    _fails(_run(ctx, lib, ("unweighted_agree", "gpu_vs_cpu", "mean_vs_cpu")))


def test_light_throughput_without_pi_fails_the_checks(ctx, broken_shaders):
    """α_1 = α_0 instead of π α_0 (cos θ / p_ω with p_ω = cos θ / π): every s ≥ 2 strategy is too dark."""
    lib = broken_shaders.edit("bidirectional/bdpt.frag", "vec3 beta = la[0] * PI;", "vec3 beta = la[0];")
    _fails(_run(ctx, lib, ("furnace_bdpt", "gpu_vs_cpu", "mean_vs_cpu", "bdpt_equals_path", "mean_bdpt_vs_path",
                           "strategies_vs_cpu")))


def test_area_pdf_without_distance_fails_the_weight_check(ctx, broken_shaders):
    """p_A = p_ω |cos θ| (no 1/d²): the weights change but still sum to 1 — unbiased, so only the check of
    the weighted strategy cells against the CPU's sees it."""
    lib = broken_shaders.edit("bidirectional/bdpt.frag", "* abs(dot(nt, wi)) / d2;\n}\n\n// The density of",
                              "* abs(dot(nt, wi));\n}\n\n// The density of")
    _fails(_run(ctx, lib, ("strategies_vs_cpu",)))


def test_strategy_filter_ignoring_t_fails_the_sum(ctx, broken_shaders):
    lib = broken_shaders.edit("bidirectional/bdpt.frag", "(u_only.x == s && u_only.y == t)", "(u_only.x == s)")
    _fails(_run(ctx, lib, ("strategies_sum",)))


def test_uniform_weights_fail_the_rmse_ratio(ctx, broken_shaders):
    """w = 1 / #strategies is unbiased (bdpt_equals_path passes) but keeps every strategy's noise."""
    lib = broken_shaders.edit("bidirectional/bdpt.frag", "float b = u_heuristic == 0 ? 2.0 : 1.0;",
                              "float b = 0.0;")
    results = _run(ctx, lib, ("rmse_ratio", "bdpt_equals_path"))
    assert results["bdpt_equals_path"].passed
    _fails({"rmse_ratio": results["rmse_ratio"]})


def test_cpu_checks_fail_for_a_planted_bias(ctx, shaders, monkeypatch):
    """The CPU side is held to the same: MIS weights that do not sum to 1 fail the GPU-vs-CPU checks."""
    real = ref.mis_weights
    monkeypatch.setattr(ref, "mis_weights", lambda *a: real(*a) ** 2)
    _fails(_run(ctx, shaders, ("gpu_vs_cpu", "mean_vs_cpu", "strategies_vs_cpu")))


def test_mirror_connections_left_in_the_mis_sum_fail_the_caustic_checks(ctx, broken_shaders):
    """The strategies connecting on the tray's mirror counted in Σ p_i^β: the caustic's s = 0 paths lose
    their weight — biased."""
    lib = broken_shaders.edit("bidirectional/bdpt.frag", "        if (pd[i - 1] || pd[i]) continue;", "")
    _fails(_run(ctx, lib, ("mean_vs_cpu_caustic", "strategies_vs_cpu_caustic")))


def test_mirror_density_as_impossible_fails_the_caustic_strategies(ctx, broken_shaders):
    """The density after a mirror 0 (the delta not cancelled): strategies beyond the mirror double-count."""
    lib = broken_shaders.edit("bidirectional/bdpt.frag", "if (u_kind[m] == MIRROR) return 1.0;",
                              "if (u_kind[m] == MIRROR) return 0.0;")
    _fails(_run(ctx, lib, ("strategies_vs_cpu_caustic",)))


def test_cpu_mirror_weights_fail_for_a_planted_bias(ctx, shaders, monkeypatch):
    """The CPU twin ignoring the mirrors in its weights fails the caustic's GPU-vs-CPU mean."""
    real = ref.mis_weights
    monkeypatch.setattr(ref, "mis_weights", lambda pl, pe, s_max, heuristic, delta=None: real(pl, pe, s_max,
                                                                                                 heuristic))
    _fails(_run(ctx, shaders, ("mean_vs_cpu_caustic", "strategies_vs_cpu_caustic")))
