"""The sampling demo: sample sets and their discrepancy, the disk and hemisphere warps, and
importance sampling's variance reduction.

Panels: (1) a 2D sample set in the unit square with its star discrepancy and the box that
attains it; (2) the wrong (r = ξ1) and right (r = √ξ1) disk warps of the same ξ, with GPU density
histograms as heat maps; (3) uniform and cosine-weighted hemisphere warps seen from above;
(4) the Monte-Carlo RMS error against N on log-log axes, uniform vs cosine-weighted sampling.

The warps, the Halton points and the histograms on screen are computed in GLSL
(``shaders/sampling/``) from the ξ (the input); the CPU references are in ``reference.py``.
"""

from __future__ import annotations

from typing import Any

import moderngl
import numpy as np

from demos.sampling.checks import CHECKS
from demos.sampling.layout import panels
from demos.sampling.metropolis import BUMPS_1D, BUMPS_2D, MAX_BUMPS, PROPOSALS
from demos.sampling.mh_panels import MetropolisDrawing
from demos.sampling.notes import NOTES, STORIES
from demos.sampling.panels import BACKGROUND, PanelDrawing
from demos.sampling.reference import (
    INTEGRANDS,
    PATTERNS,
    convergence,
    inner_ring_share,
    integrand,
    sample_set,
    star_discrepancy,
)
from viewer.demo import Demo, Frame
from viewer.draw import Dots, DynamicVertexArray, ThickLines
from viewer.gl import capture
from viewer.labels import Labels
from viewer.params import Bool, Choice, Float, Int, ParamError, Points, Schema, Values

WARP_KINDS = {"disk_naive": 0, "disk_uniform": 1, "hemisphere_uniform": 2, "hemisphere_cosine": 3}
PANELS = ("all", "points", "disk", "hemisphere", "convergence", "metropolis")
# where a parameter is read: the sample-set panels draw ξ and its warps, the plot the MC runs
_SETS = {"panel": ("all", "points", "disk", "hemisphere")}
_PLOT = {"panel": ("all", "convergence")}
_MH = {"panel": ("metropolis",)}

class SamplingDemo(MetropolisDrawing, PanelDrawing, Demo):
    id = "sampling"
    title = "Sampling: discrepancy, warps and importance sampling"
    section = "5. Ray-based graphics"  # discrepancy, rotated grid; ray sampling is in 6. Illumination
    topics = ("super-sampling patterns", "stratified sampling", "rotated grid", "Halton sequence",
              "discrepancy", "inversion method", "uniform disk sampling", "hemisphere sampling",
              "importance sampling", "Monte-Carlo estimator", "Metropolis sampling", "Metropolis-Hastings",
              "burn-in", "detailed balance")
    notes = NOTES

    checks = CHECKS

    schema = Schema((
        Choice("panel", "all", "Which panel fills the view: all four, or one of them large",
               choices=PANELS, group="view"),
        Choice("pattern", "random", "The 2D sample set ξ in the unit square (also fed to the warps)",
               choices=PATTERNS, group="samples", when=_SETS),
        Int("n_samples", 128, "N: samples in the set (grid patterns use ⌊√N⌋²)", lo=1, hi=1024,
            group="samples", when=_SETS),
        Int("seed", 1, "Seed of the random patterns (random, stratified) and of the MC runs", lo=0,
            hi=100000, group="samples"),
        Int("hist_samples", 16384, "ξ warped into each density histogram", lo=256, hi=65536,
            group="histogram", when={"panel": ("all", "disk")}),
        Int("bins", 24, "k: the histograms have k×k bins over [-1, 1]²", lo=4, hi=64, group="histogram",
            when={"panel": ("all", "disk")}),
        Choice("integrand", "cos_power", "f on the hemisphere: cos^m θ, or 1 − cos θ (light from the horizon)",
               choices=INTEGRANDS, group="monte carlo", when=_PLOT),
        Float("power", 1.0, "m in f = cos^m θ (m = 1: irradiance, ∫ cos θ dω = π)", lo=0.0, hi=32.0,
              step=0.5, group="monte carlo", when={"integrand": "cos_power", **_PLOT}),
        Int("trials", 16, "Independent seeded runs averaged into each RMS error", lo=1, hi=64,
            group="monte carlo", when=_PLOT),
        Bool("show_box", True, "Outline the anchored box [0, v1) × [0, v2) that attains D*", group="view",
             when={"panel": ("all", "points")}),
        Choice("proposal", "symmetric", "mutate(X): a symmetric random walk (Metropolis), a drifted walk "
               "with the Hastings ratio, or the drifted walk without it (breaks detailed balance)",
               choices=PROPOSALS, group="metropolis", when=_MH),
        Float("width", 1.5, "σ: the mutation's step width, X' = X + δ + σ z", lo=0.05, hi=50.0, log=True,
              group="metropolis", when=_MH),
        Float("drift", 0.5, "δ/σ: the drifted walk's mean step along +x (the asymmetric T)", lo=0.0, hi=2.0,
              step=0.05, group="metropolis", when={"panel": ("metropolis",), "proposal": ("hastings", "no_hastings")}),
        Int("chain_steps", 1000, "n: steps of every chain", lo=8, hi=8192, group="metropolis", when=_MH),
        Int("burn_in", 100, "Steps left out of the histograms (greyed in the trace)", lo=0, hi=4096,
            group="metropolis", when=_MH),
        Int("n_chains", 16, "Independent chains of width σ pooled into the histograms", lo=1, hi=256,
            group="metropolis", when=_MH),
        Float("start", 3.0, "X0: every chain starts here (2D: at (X0, X0))", lo=-4.0, hi=4.0, group="metropolis",
              when=_MH),
        Points("bumps_1d", BUMPS_1D, "The 1D target f(x) = Σ w exp(−(x − μ)²/(2s²)): one row μ, s, w per bump "
               "(s ≥ 0.05, w ≥ 0)", dim=3, lo=-5.0, hi=5.0, min_count=1, max_count=MAX_BUMPS, group="metropolis",
               when=_MH),
        Points("bumps_2d", BUMPS_2D, "The 2D target: one row μx, μy, s, w per bump (s ≥ 0.05, w ≥ 0)", dim=4,
               lo=-4.0, hi=4.0, min_count=1, max_count=MAX_BUMPS, group="metropolis", when=_MH),
        Float("dot_size", 7.0, "Dot diameter at 540 px of view height (the plot's dots keep 7 px)", lo=1.0,
              hi=24.0, unit="px", group="view", when=_SETS),
    ))

    stories = STORIES

    @classmethod
    def validate(cls, values: Values) -> None:
        """Grid patterns round N down to a square (valid); the targets need bumps of width s ≥ 0.05 and
        weight w ≥ 0, at least one w > 0; the burn-in must leave steps to record."""
        for name, col in (("bumps_1d", 1), ("bumps_2d", 2)):
            b = np.asarray(values[name], dtype=np.float64)
            if np.any(b[:, col] < 0.05):
                raise ParamError(f"parameter '{name}': a bump's width s = {b[:, col].min():g} is below 0.05")
            if np.any(b[:, col + 1] < 0) or not np.any(b[:, col + 1] > 0):
                raise ParamError(f"parameter '{name}': weights must be ≥ 0 with at least one > 0")
        if values.burn_in >= values.chain_steps:
            raise ParamError(f"parameter 'burn_in': {values.burn_in} leaves none of the {values.chain_steps} "
                             "steps for the histograms (burn_in < chain_steps)")

    # --- GL --------------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        self.warp_prog = gl.program("sampling/warp.vert", varyings=["out_sample"])
        self.warp_in = DynamicVertexArray(gl, self.warp_prog, "2f", ("in_xi",), 4096)
        self.halton_prog = gl.program("sampling/halton.vert", varyings=["out_halton"])
        self.halton_in = DynamicVertexArray(gl, self.halton_prog, "1f", ("in_index",), 1024)
        self.hist_prog = gl.program("sampling/hist.vert", "sampling/hist.frag")
        self.hist_in = DynamicVertexArray(gl, self.hist_prog, "2f", ("in_xi",), 16384)
        self.heat_prog = gl.program("sampling/heat.vert", "sampling/heat.frag")
        quad = np.array([[0, 0], [1, 0], [0, 1], [1, 1]], dtype="f4")
        self.quad_vbo = gl.buffer(quad)
        self.heat_vao = gl.vertex_array(self.heat_prog, [(self.quad_vbo, "2f", "in_pos")])
        self.hist_tex: dict[str, moderngl.Texture] = {}
        self.hist_bins = 0
        self.lines = ThickLines(gl)
        self.dots = Dots(gl, 4096)
        self.labels = Labels(gl)
        self._key: tuple | None = None
        self._mc_key: tuple | None = None
        self.data: dict[str, Any] = {}
        self.mc: dict[str, np.ndarray] = {}
        self._mh_setup()

    # --- GPU computations (each from the ξ inputs) ---------------------------------------------
    def gpu_halton(self, n: int, start: int = 1) -> np.ndarray:
        """``(Φ_2(i), Φ_3(i))`` for ``i = start .. start + n − 1``, in GLSL: ``(n, 2)`` float64."""
        idx = np.arange(start, start + n, dtype=np.float64).reshape(-1, 1)
        count = self.halton_in.write(idx)
        return capture(self.halton_in.vao, count, 2) if count else np.zeros((0, 2))

    def gpu_warp(self, kind: str, xi: np.ndarray) -> np.ndarray:
        """Warp ``xi`` ``(n, 2)`` in GLSL: ``(n, 4)`` float64 rows of point x, y, z and its pdf."""
        count = self.warp_in.write(np.asarray(xi, dtype=np.float64).reshape(-1, 2))
        self.warp_prog.set(u_warp=WARP_KINDS[kind])
        return capture(self.warp_in.vao, count, 4) if count else np.zeros((0, 4))

    def _hist_texture(self, kind: str, bins: int) -> moderngl.Texture:
        """The k×k float texture the heat map of ``kind`` samples (made again when k changes)."""
        if bins != self.hist_bins:
            for k in list(self.hist_tex):
                self.gl.release(self.hist_tex.pop(k))
            self.hist_bins = bins
        if kind not in self.hist_tex:
            tex = self.gl.texture((bins, bins), 1, dtype="f4")
            tex.filter = moderngl.NEAREST, moderngl.NEAREST
            self.hist_tex[kind] = tex
        return self.hist_tex[kind]

    def gpu_histogram(self, kind: str, xi: np.ndarray, bins: int) -> np.ndarray:
        """Bin the GLSL warp of ``xi`` into a k×k float target by additive blending of 1-px points;
        ``(k, k)`` float64 counts, top row first. The counts stay in a texture for the heat map."""
        ctx = self.ctx
        count = self.hist_in.write(np.asarray(xi, dtype=np.float64).reshape(-1, 2))
        with self.gl.offscreen((bins, bins), components=1, dtype="f4", depth=False) as target:
            self.hist_prog.set(u_warp=WARP_KINDS[kind], u_bins=bins)
            ctx.disable(moderngl.DEPTH_TEST)
            ctx.enable(moderngl.BLEND | moderngl.PROGRAM_POINT_SIZE)
            ctx.blend_func = moderngl.ONE, moderngl.ONE
            ctx.blend_equation = moderngl.FUNC_ADD
            if count:
                self.hist_in.vao.render(moderngl.POINTS, vertices=count)
            ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
            ctx.disable(moderngl.BLEND)
            counts = target.read()[..., 0]
        self._hist_texture(kind, bins).write(np.ascontiguousarray(counts[::-1]).tobytes())  # GL rows: bottom first
        return counts.astype(np.float64)

    def xi(self, values: Values | None = None) -> np.ndarray:
        """The sample set ξ ``(N, 2)``: Halton from GLSL, the other patterns from numpy."""
        v = values or self.values
        if v.pattern == "halton":
            return self.gpu_halton(v.n_samples)
        return sample_set(v.pattern, v.n_samples, v.seed)

    def hist_xi(self, values: Values | None = None) -> np.ndarray:
        """The (larger) ξ set behind the density histograms ``(hist_samples, 2)``."""
        v = values or self.values
        if v.pattern == "halton":
            return self.gpu_halton(v.hist_samples)
        return sample_set(v.pattern, v.hist_samples, v.seed + 1)

    # --- per-frame data ------------------------------------------------------------------------
    def _update(self) -> None:
        v = self.values
        key = (v.pattern, v.n_samples, v.seed, v.hist_samples, v.bins)
        if key != self._key:
            xi = self.xi()
            d, corner = star_discrepancy(xi)
            data: dict[str, Any] = {"xi": xi, "discrepancy": d, "box": corner}
            for kind in WARP_KINDS:
                data[kind] = self.gpu_warp(kind, xi)
            hxi = self.hist_xi()
            for kind in ("disk_naive", "disk_uniform"):
                data["hist_" + kind] = self.gpu_histogram(kind, hxi, v.bins)
            self.data, self._key = data, key
        mc_key = (v.integrand, v.power, v.seed, v.trials)
        if mc_key != self._mc_key:
            self.mc, self._mc_key = convergence(v.integrand, v.power, v.seed, v.trials), mc_key

    def render(self, frame: Frame) -> None:
        self._update()
        frame.use()
        h = frame.rect[3]
        ctx = self.ctx
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.enable(moderngl.BLEND | moderngl.PROGRAM_POINT_SIZE)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        self.scale = max(h, 1) / 540
        self.lines.scale = self.scale
        self.dots.scale = self.scale
        frame.clear(frame.rect, BACKGROUND)
        panel = self.values.panel
        draw = {"points": self._points, "disk": self._disk, "hemisphere": self._hemisphere,
                "convergence": self._convergence, "metropolis": self._metropolis}
        self.labels.begin(frame)
        for name, inner, label_scale in panels(panel, frame.rect, frame.scale):
            self.labels.scale = label_scale  # "all": words sized for most of the view, not a quarter
            self._panel(frame, inner, draw[name])
        ctx.disable(moderngl.BLEND)
        ctx.viewport = frame.rect

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """The sample, warp, histogram bin or chain state under ``pixel`` and its computation."""
        from demos.sampling.explain import explain_pixel

        return explain_pixel(self.values, pixel, size)

    # --- live numbers ---------------------------------------------------------------------------
    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        """N, the star discrepancy and its box, inner-ring shares, MC estimates and errors; on the
        Metropolis panel the acceptance rates and the samples kept."""
        v = self.values
        if v.panel == "metropolis" and self.mh:
            one, two = self.mh["1d"], self.mh["2d"]
            return {"samples kept (1D, 2D)": (len(one["samples"]), len(two["samples"])),
                    "acceptance rate at σ (1D, 2D)": (one["acceptance_sigma"], two["acceptance_sigma"]),
                    "mean of X after burn-in (1D)": float(one["samples"].mean()),
                    "target mean Σ w s μ / Σ w s (1D)": _target_mean(v.bumps_1d)}
        if not self.data or not self.mc:
            return {}
        _, exact = integrand(v.integrand, v.power)
        err_u, err_c = self.mc["uniform"], self.mc["cosine"]
        return {
            "N (used)": len(self.data["xi"]),
            "star discrepancy D*": self.data["discrepancy"],
            "box [0,v1)x[0,v2)": self.data["box"],
            "share r<0.25 naive (expect 0.25)": inner_ring_share(self.data["disk_naive"]),
            "share r<0.25 uniform (expect 0.0625)": inner_ring_share(self.data["disk_uniform"]),
            "exact integral": exact,
            f"RMS error uniform / cosine at N={int(self.mc['n'][-1])}": (float(err_u[-1]), float(err_c[-1])),
            "variance ratio uniform/cosine": float(err_u[-1] ** 2 / max(err_c[-1] ** 2, 1e-300)),
        }


def _target_mean(bumps) -> float:
    """The 1D target's mean: the bumps' centres weighted by their masses ``w s``."""
    b = np.asarray(bumps, dtype=np.float64)
    b = b[b[:, 2] > 0]
    return float(np.sum(b[:, 0] * b[:, 1] * b[:, 2]) / np.sum(b[:, 1] * b[:, 2]))


DEMO = SamplingDemo
