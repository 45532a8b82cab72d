"""The brdf demo: the lecture's categories of materials as BRDFs, the rendering equation, and area lights.

Views: ``lobe`` (the 3D lobe of f_r for a chosen light direction, and its slice in the plane of
incidence as a polar plot and a graph), ``radiance`` (a sphere under the sun or a uniform sky, the
sky by Monte Carlo with the GLSL sampler, and each pixel's standard error), ``area`` (a floor and a
ball under a square or spherical light: the lecture's sum of point lights, random points by area
and random directions by solid angle side by side, with their standard errors below).

Every BRDF evaluation and sample on screen is GLSL (``shaders/brdf/brdf.glsl``); the CPU reference
is ``reference.py`` (BRDFs) and ``scene.py`` (geometry, exact irradiance).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from demos.brdf import reference as ref
from demos.brdf import scene
from demos.brdf.checks import CHECKS
from demos.brdf.light_views import LightViews, area_uniforms, radiance_uniforms
from demos.brdf.lobe_view import LobeView
from demos.brdf.notes import NOTES
from demos.brdf.overlay import Overlay
from demos.brdf.passes import EstimatePass, material_uniforms
from demos.brdf.reference import BACKGROUND, CAMERA_DEFAULTS
from viewer.camera import OrbitCamera
from viewer.demo import Demo, Frame, Step, Story
from viewer.draw import DynamicVertexArray, ThickLines
from viewer.gl import capture
from viewer.params import Bool, Choice, Float, Int, Schema, Values

VIEWS = ("lobe", "radiance", "area")
_LIT = {"view": ("radiance", "area")}
_AREA = {"view": "area"}


def material_from_values(v: Values) -> dict[str, Any]:
    """The material dict of the panel's values."""
    return ref.material(v.material, v.kd, v.ks, v.n)


class BrdfDemo(Demo):
    id = "brdf"
    title = "BRDFs, the rendering equation and area lights"
    section = "6. Illumination"
    topics = ("categories of materials", "BRDF", "mirror", "Lambert", "normalised Phong", "Blinn–Phong",
              "retro-reflection", "reciprocity", "albedo and energy conservation", "rendering equation",
              "importance sampling", "area lights", "soft shadows", "sampling by area and by solid angle")
    notes = NOTES
    checks = CHECKS
    uses_camera = True
    camera_defaults = CAMERA_DEFAULTS

    schema = Schema((
        Choice("view", "lobe", "lobe: f_r's lobe and slices; radiance: a lit sphere; area: area lights",
               choices=VIEWS, group="view"),
        Choice("material", "phong", "The lecture's category of material (its BRDF)", choices=ref.TYPES,
               group="material"),
        Float("kd", 0.25, "k_d: diffuse reflectance (the Lambert part, f = k_d/π)", lo=0.0, hi=1.0, step=0.01,
              group="material", when={"material": ("lambert", "phong", "blinn_phong", "retro")}),
        Float("ks", 0.7, "k_s: specular reflectance (albedo of the lobe at normal incidence)", lo=0.0, hi=1.0,
              step=0.01, group="material", when={"material": ("mirror", "phong", "blinn_phong", "retro")}),
        Float("n", 20.0, "n: the lobe's exponent (larger = narrower, glossier)", lo=1.0, hi=256.0, log=True,
              group="material", when={"material": ref.LOBED}),
        Float("theta_i", 40.0, "θi: the light's angle from the normal (lobe view; the sun's in the radiance view)",
              lo=0.0, hi=89.0, unit="°", group="light", when={"view": ("lobe", "radiance")}),
        Float("phi_i", 0.0, "φi: the light's azimuth", lo=-180.0, hi=180.0, unit="°", group="light",
              when={"view": ("lobe", "radiance")}),
        Choice("light", "sun", "Radiance view: a distant sun (E from θi, φi) or a uniform sky (Monte Carlo)",
               choices=("sun", "sky"), group="light", when={"view": "radiance"}),
        Float("sun_e", 3.0, "E: the sun's irradiance on a surface facing it", lo=0.0, hi=20.0, group="light",
              when={"view": "radiance", "light": "sun"}),
        Float("sky", 1.0, "L: the sky's radiance, the same from every direction", lo=0.0, hi=10.0, group="light",
              when={"view": "radiance", "light": "sky"}),
        Choice("shape", "sphere", "Area view: the light's shape", choices=scene.SHAPES, group="area light",
               when=_AREA),
        Float("light_size", 0.35, "Side of the square / radius of the sphere", lo=0.05, hi=1.2, unit="m",
              group="area light", when=_AREA),
        Float("light_height", 1.1, "Height of the light's centre above the floor", lo=0.8, hi=2.5, unit="m",
              group="area light", when=_AREA),
        Float("le", 6.0, "L_e: the light's radiance", lo=0.0, hi=50.0, group="area light", when=_AREA),
        Choice("left", "area", "Left estimator", choices=scene.ESTIMATORS, group="area light", when=_AREA),
        Choice("right", "solid_angle", "Right estimator", choices=scene.ESTIMATORS, group="area light",
               when=_AREA),
        Int("k", 4, "K: the point-light sum uses K×K point lights", lo=1, hi=32, group="area light", when=_AREA),
        Bool("occluder", True, "A ball between the light and the floor (soft shadow)", group="area light",
             when=_AREA),
        Int("spp", 16, "N: Monte Carlo samples per pixel (sky, area lights)", lo=1, hi=1024,
            group="monte carlo", when=_LIT),
        Int("seed", 1, "Seed of the per-pixel random streams", lo=0, hi=100000, group="monte carlo", when=_LIT),
        Float("render_scale", 1.0, "Trace the radiance and area views at this fraction of the view's "
              "resolution (0.5: 4× faster while orbiting)", lo=0.25, hi=1.0, step=0.05, group="view", when=_LIT),
        Float("exposure", 1.0, "Radiance × exposure is shown (sRGB, clipped at 1)", lo=0.05, hi=20.0, log=True,
              group="view", when=_LIT),
    ))

    stories = {
        "materials": Story("The lecture's categories of materials", (
            Step("Ideal specular: a perfect mirror sends all light from ωi along R(ωi) — a delta, no lobe.",
                 {"material": "mirror", "ks": 1.0}),
            Step("Ideal diffuse (Lambert): f_r = k_d/π, the same in every direction — the lobe is a hemisphere.",
                 {"material": "lambert", "kd": 0.8}),
            Step("Glossy (normalised Phong, n = 8): most light leaves around the mirror direction R(ωi).",
                 {"material": "phong", "kd": 0.1, "ks": 0.85, "n": 8.0}),
            Step("n = 120: a narrower, taller lobe (the (n+2)/2π factor keeps the albedo), a sharper highlight.",
                 {"material": "phong", "kd": 0.1, "ks": 0.85, "n": 120.0}),
            Step("Blinn–Phong (N·H)^n: at θi = 70° its lobe is squashed towards the horizon, not a copy of "
                 "Phong's round one.", {"material": "blinn_phong", "kd": 0.1, "ks": 0.85, "n": 60.0,
                                        "theta_i": 70.0}),
            Step("Retro-reflective: light goes back toward the source (road signs, the full moon).",
                 {"material": "retro", "kd": 0.1, "ks": 0.85, "n": 12.0, "theta_i": 50.0}),
        )),
        "rendering_equation": Story("The rendering equation under a light", (
            Step("A Lambert sphere under the sun: L_o = (k_d/π) E cos θi — brightest where it faces the sun.",
                 {"view": "radiance", "material": "lambert", "kd": 0.8, "light": "sun"}),
            Step("Glossy (Phong, n = 40) under the same sun: the lobe makes a highlight where R(ωo) meets the sun.",
                 {"view": "radiance", "material": "phong", "kd": 0.3, "ks": 0.6, "n": 40.0, "light": "sun"}),
            Step("Under a uniform sky, L_o = L ρ(ωo): a Lambert sphere is flat k_d L everywhere, and cosine "
                 "sampling has f cos/p = k_d exactly — no noise (standard error 0, right).",
                 {"view": "radiance", "material": "lambert", "kd": 0.8, "light": "sky", "spp": 4}),
            Step("Glossy under the sky with N = 4: the estimate is noisy; the albedo falls towards the rim "
                 "(the lobe dips below the horizon).",
                 {"view": "radiance", "material": "phong", "kd": 0.2, "ks": 0.8, "n": 20.0, "light": "sky",
                  "spp": 4}),
            Step("N = 256: 64× the samples, 1/8 of the standard error (1/√N).",
                 {"view": "radiance", "material": "phong", "kd": 0.2, "ks": 0.8, "n": 20.0, "light": "sky",
                  "spp": 256}),
        )),
        "area_lights": Story("Area lights: from point lights to the integral", (
            Step("One point light (K = 1): a hard shadow (left). Right: the true soft shadow, by solid angle.",
                 {"view": "area", "shape": "square", "light_size": 0.8, "left": "points", "k": 1,
                  "right": "solid_angle", "spp": 64}),
            Step("K = 3: nine point lights, nine overlapping hard shadows — bands in the penumbra.",
                 {"view": "area", "shape": "square", "light_size": 0.8, "left": "points", "k": 3,
                  "right": "solid_angle", "spp": 64}),
            Step("K = 16: the sum converges to the area integral (the midpoint rule).",
                 {"view": "area", "shape": "square", "light_size": 0.8, "left": "points", "k": 16,
                  "right": "solid_angle", "spp": 64}),
            Step("A spherical light, N = 16: random points by area (left) waste half on its far side and vary "
                 "as 1/d²; by solid angle (right) the noise is far lower (bottom: standard errors).",
                 {"view": "area", "shape": "sphere", "left": "area", "right": "solid_angle", "spp": 16}),
            Step("A larger, lower light: a wider penumbra, a smaller umbra.",
                 {"view": "area", "shape": "sphere", "light_size": 0.6, "light_height": 1.4, "left": "area",
                  "right": "solid_angle", "spp": 64}),
        )),
    }

    # --- GL --------------------------------------------------------------------------------------
    def setup(self) -> None:
        gl = self.gl
        self.capture_prog = gl.program("brdf/capture.vert", varyings=["out_eval", "out_sample"])
        self.capture_in = DynamicVertexArray(gl, self.capture_prog, "3f 3f 2f", ("in_wo", "in_wi", "in_u"), 4096)
        self.sample_prog = gl.program("brdf/sample.vert", varyings=["out_sample"])
        self.sample_in = DynamicVertexArray(gl, self.sample_prog, "2f", ("in_u",), 1 << 16)
        self.mc = EstimatePass(gl, "brdf/mc.frag")
        self.lines = ThickLines(gl)
        self.overlay = Overlay(gl)
        self.lobe = LobeView(gl, self.capture_in, self.lines, self.overlay)
        self.lights = LightViews(gl, self.lines, self.overlay.labels)

    # --- GPU computations for the checks (the shaders the pictures use) -------------------------
    def gpu_capture(self, m: ref.Material, wo: np.ndarray, wi: np.ndarray, u: np.ndarray) -> np.ndarray:
        """GLSL ``(f(wo, wi), pdf(wo, wi), f(wi, wo), 0, brdf_sample(wo, u))`` per row: ``(n, 8)`` float64."""
        rows = np.hstack([np.asarray(wo).reshape(-1, 3), np.asarray(wi).reshape(-1, 3), np.asarray(u).reshape(-1, 2)])
        n = self.capture_in.write(rows)
        self.capture_prog.set(**material_uniforms(m))
        return capture(self.capture_in.vao, n, 8)

    def gpu_samples(self, m: ref.Material, wo: np.ndarray, u: np.ndarray) -> np.ndarray:
        """GLSL ``brdf_sample(wo, u)`` for one ``wo`` ``(3,)`` and many ``u`` ``(n, 2)``: ``(n, 4)`` (wi, pdf)."""
        n = self.sample_in.write(np.asarray(u).reshape(-1, 2))
        self.sample_prog.set(u_wo=tuple(float(x) for x in wo), **material_uniforms(m))
        return capture(self.sample_in.vao, n, 4)

    def gpu_albedo(self, m: ref.Material, thetas: tuple[float, float, int], replicas: int, spp: int,
                   seed: int) -> np.ndarray:
        """GPU Monte Carlo of ρ(θo) for θo = θ0 + j Δθ, j < count (``thetas = (θ0, Δθ, count)``, degrees):
        ``(replicas, count, 2)`` float64 of each replica's mean and mean square of f cos / p."""
        t0, dt, count = thetas
        self.mc.run("albedo", (count, replicas), {**material_uniforms(m), "u_theta0": float(t0),
                                                  "u_dtheta": float(dt), "u_spp": int(spp), "u_seed": int(seed)})
        return self.mc.read("albedo")[..., :2]

    def radiance_estimate(self, values: Values, cam: OrbitCamera, size: tuple[int, int]) -> np.ndarray:
        """The radiance view's float pass: ``(h, w, 4)`` (mean, variance of one sample, covered, 1)."""
        self.lights.radiance.run("check", size, radiance_uniforms(values, material_from_values(values), cam, size))
        return self.lights.radiance.read("check")

    def area_estimate(self, values: Values, cam: OrbitCamera, size: tuple[int, int], estimator: str) -> np.ndarray:
        """The area view's float pass for one estimator: ``(h, w, 4)``."""
        u = area_uniforms(values, material_from_values(values), cam, size, estimator)
        self.lights.area.run("check", size, u)
        return self.lights.area.read("check")

    def lobe_vertices(self, values: Values) -> np.ndarray:
        """The lobe mesh as ``brdf/lobe.vert`` displaces it: ``(n, 4)`` local position and f."""
        return self.lobe.capture_lobe(material_from_values(values), ref.direction(values.theta_i, values.phi_i))

    def explain(self, pixel: tuple[int, int], size: tuple[int, int], camera) -> object:
        """The lecture's computation for ``pixel``: the lobe's f_r, the sphere's L_o, the area light's E."""
        from demos.brdf.explain import explain_pixel

        return explain_pixel(self.values, pixel, size, camera, getattr(self, "_scale", 1.0))

    # --- drawing ---------------------------------------------------------------------------------
    def render(self, frame: Frame) -> None:
        v = self.values
        frame.use()
        frame.clear(frame.rect, BACKGROUND)
        self.overlay.labels.begin(frame)
        self._scale = frame.scale
        self.lines.scale = float(np.clip(frame.rect[3] / 540, 0.35, 2.0))
        m = material_from_values(v)
        if v.view == "lobe":
            texts = self.lobe.draw(frame, m, v.theta_i, v.phi_i, self.lines.scale)
        elif v.view == "radiance":
            texts = self.lights.draw_radiance(frame, v, m)
        else:
            texts = self.lights.draw_area(frame, v, m)
        self.overlay.draw(frame.rect, texts)
        self.ctx.viewport = frame.rect

    def info(self, size: tuple[int, int]) -> dict[str, Any]:
        """The material's albedo at the light's angle and at normal incidence, f_r towards the mirror
        direction, and the current view's numbers (mean radiance, standard errors)."""
        v = self.values
        m = material_from_values(v)
        wi = ref.direction(v.theta_i, v.phi_i)
        out: dict[str, Any] = {
            f"albedo ρ(θ = {v.theta_i:.0f}°) (quadrature)": float(ref.albedo(m, wi)[0]),
            "albedo at normal incidence": ref.albedo_normal_incidence(m),
            "f_r(R(ωi), ωi) (sr⁻¹)": float(ref.evaluate(m, ref.mirror_direction(wi), wi)[0]),
        }
        if v.view != "lobe":
            out.update(self.lights.stats)
        return out


DEMO = BrdfDemo
