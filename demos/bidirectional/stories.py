"""The bidirectional demo's lecture stories (each step: defaults + its parameters)."""

from __future__ import annotations

from viewer.demo import Step, Story

STORIES = {
    "why_bidirectional": Story("A light facing the ceiling: path tracing vs BDPT", (
        Step("The path tracer (NEE + MIS) in a room lit only by a light facing the ceiling: the floor and walls "
             "see light only through the bright patch above it — grainy at N = 16.",
             {"view": "image", "estimator": "path", "spp": 16}),
        Step("Bidirectional path tracing at the same N: light subpaths land on that patch, and every camera vertex "
             "connects to them.", {"view": "image", "estimator": "bdpt", "spp": 16}),
        Step("Side by side at equal samples, with each one's RMSE against the converged image.",
             {"view": "compare", "spp": 16}),
        Step("Hang the light closer to the ceiling: the patch shrinks, the path tracer's noise grows.",
             {"view": "compare", "spp": 16, "light_drop": 0.03}),
    )),
    "strategies": Story("The strategies (s, t) and their weights", (
        Step("Every strategy on its own, unweighted: each row is one path length k, each cell an estimate of it — "
             "s = 0 (hit the light) is noisy, s = 1 (NEE) good for direct light, s = 2 for the ceiling patch.",
             {"view": "strategies", "weighted": False, "max_length": 4, "spp": 16}),
        Step("Weighted by the power heuristic: each cell keeps the paths its strategy samples best; the cells sum "
             "to the image (a check).", {"view": "strategies", "weighted": True, "max_length": 4, "spp": 16}),
        Step("The balance heuristic: weights ∝ p_s — similar, a little noisier.",
             {"view": "strategies", "heuristic": "balance", "max_length": 4, "spp": 16}),
        Step("Uniform weights 1/k: still unbiased, but every strategy's worst noise is kept.",
             {"view": "compare", "heuristic": "uniform", "spp": 16}),
    )),
    "furnace": Story("The furnace: an exact answer", (
        Step("Inside a sphere of albedo 0.5 emitting 0.5 the radiance is 1 everywhere; paths of at most k vertices "
             "give 1 − 0.5^k (k = 8: 0.9961).", {"scene": "furnace", "max_length": 8, "spp": 16}),
        Step("The published Cornell box: here the light faces down and BDPT and path tracing do about as well.",
             {"scene": "cornell", "view": "compare", "spp": 16}),
    )),
    "caustic": Story("A caustic, and equal time", (
        Step("The light faces a mirror tray that throws it onto the ceiling (a caustic, L S D); the room below is "
             "lit only by that (L S D D E). The path tracer can reach the light only by hitting it through the "
             "mirror: the room is fireflies.", {"scene": "caustic", "view": "image", "estimator": "path",
                                                "spp": 16}),
        Step("BDPT at the same N: the light subpath bounces off the mirror to the ceiling, and s = 3, t = 2 "
             "connects that vertex to the camera's first one — the room is smooth. The ceiling itself stays "
             "grainy in both: its paths have one camera vertex after the mirror, so only s = 0 (or light tracing, "
             "t = 1, not traced here) reaches them.", {"scene": "caustic", "view": "compare", "spp": 16}),
        Step("Equal time: a BDPT sample costs about r = 2 path-tracing samples (measured in the window; a fixed, "
             "measured r in pictures), so the path tracer gets N·r samples — and is still noisier in the room.",
             {"scene": "caustic", "view": "compare", "compare_at": "time", "spp": 16}),
        Step("Equal time in the room lit from the ceiling patch.",
             {"view": "compare", "compare_at": "time", "spp": 16}),
    )),
}
