"""The transfer-function demo's notes (the lecture's formulas) and its stories."""

from __future__ import annotations

from viewer.demo import Step, Story

_ML_STORY = {"volume": "marschner_lobb", "resolution": 41, "tf_preset": "iso_band", "step": 0.004,
             "classification": "post"}

NOTES = r"""
**Volume rendering equation** (emission–absorption along a ray from $s_0$ to the eye at $D$):

$$I(D) = I_0\,T(s_0, D) + \int_{s_0}^{D} q(s)\,T(s, D)\,ds,\qquad T(s, D) = e^{-\int_s^D \kappa(t)\,dt}$$

**Ray casting** evaluates it per pixel: a ray from the eye through the pixel centre
($(PV)^{-1}$ applied to the pixel's NDC point on the near plane), clipped to the volume's box
by the slab method ($t_{entry} = \max_a \min(t_a, t_b)$, $t_{exit} = \min_a \max(t_a, t_b)$),
sampled at $t_k = t_{entry} + (k + \tfrac12)\,\Delta s$.

**Discretisation**: with $T_i = T(s_{i-1}, s_i) = 1 - \alpha_i$ and $c_i$ the light emitted in
step $i$,
$$I(D) = \sum_{i=0}^{n} c_i \prod_{j=i+1}^{n} T_j,\qquad c_0 = I(s_0).$$

**Compositing** (colours $c$ not premultiplied, $C_i = \alpha_i c_i$):

- front-to-back, from the eye: $C_{dst} \leftarrow C_{dst} + (1 - \alpha_{dst})\,\alpha\,c$,
  $\alpha_{dst} \leftarrow \alpha_{dst} + (1 - \alpha_{dst})\,\alpha$ — and **early ray
  termination** once $\alpha_{dst} \geq$ `termination`, as nothing behind can show;
- back-to-front, towards the eye: $C_{dst} \leftarrow (1 - \alpha)\,C_{dst} + \alpha\,c$.

Both give the same image (switching `compositing` changes nothing visible); only
front-to-back can stop early.

**Opacity correction**: a transfer function's $\alpha$ is the opacity of a slab $\Delta s_0$
thick; for a step $\Delta s$, $\alpha' = 1 - (1 - \alpha)^{\Delta s / \Delta s_0}$. Without it,
large steps look too thin (and show wood-grain bands either way).

**Transfer function** $v \mapsto (r, g, b, \alpha)$: piecewise linear through the nodes you
drag in the inset (drawn over the log-scale histogram of the volume's values). Click the plot
to add an opacity node, right-click a node to delete it, drag the markers on the colour strip.

**Pre- vs post-interpolative classification**: *post* reconstructs the scalar (trilinear)
and then classifies it; *pre* classifies every voxel and interpolates the optical properties
(here the associated colours $\alpha c$, so transparent voxels bleed no colour). On the
frog's **labels** the difference is the lesson: interpolating label 10 (liver) against 0
(air) passes through labels 1–9, so *post* paints false tissues on every boundary.
Nearest reconstruction makes both the same.

**Empty-space skipping** (Krüger–Westermann; `skipping`): most of a ray crosses air. The volume is
cut into macro cells of $B^3$ voxels (`macro_cell`); each stores the least and largest value its
samples can reconstruct — trilinear interpolation at texel coordinate $x$ reads voxels
$\lfloor x - \tfrac12 \rfloor$ and $\lfloor x - \tfrac12 \rfloor + 1$, so the cell's voxels are
**padded by one** on every side. A cell is empty when the transfer function is transparent over
its whole range, $\max_{v \in [\min, \max]} \alpha(v) = 0$ (a piecewise-linear $\alpha$ peaks at
an end or a node), rebuilt whenever the transfer function changes. The ray walks the cells in
order by **3D-DDA — the uniform grid of `ray_tracing`, reused**: start in the cell of
$o + t_{entry}\,\vec d$, $\text{step}_a = \operatorname{sign}(d_a)$, $t_{max,a}$ where the ray
crosses the cell's next face, $\Delta t_a = s_a / |d_a|$; leave at
$t_{out} = \min_a t_{max,a}$, step to the neighbour across that face and
$t_{max,a} \mathrel{+}= \Delta t_a$. In an empty cell the samples with $t_k < t_{out}$, i.e.
$k < \lceil (t_{out} - t_{entry})/\Delta s - \tfrac12 \rceil$, are skipped; elsewhere they are
taken as before — so the picture is the same, only cheaper, and early ray termination still ends
the walk. `show = skipped_cells` colours each pixel by the empty cells its ray skipped.
"""

# each step is self-contained (defaults + its own parameters), so any step can be shown alone
STORIES = {
    "ray_casting": Story("Sampling, classification and compositing", (
        Step("The frog's tissue labels ray cast through a 3D texture: pre-interpolative classification, "
             "Δs = Δs0 = 0.005, front-to-back.", {}),
        Step("Step 8× larger (Δs = 0.04) with no opacity correction: fewer samples of the same α, so "
             "the frog turns thin and shows the rings of the coarse sampling.",
             {"step": 0.04, "opacity_correction": False}),
        Step("Opacity correction α' = 1 - (1 - α)^(Δs/Δs0) restores the opacity at Δs = 0.04, but steps "
             "of 5 voxels still jump over thin bones and vessels and turn surfaces into stair steps.",
             {"step": 0.04}),
        Step("Post-interpolative on labels: interpolating liver (10) against air (0) passes through "
             "labels 1-9, so false tissues fringe every organ.", {"classification": "post"}),
        Step("Pre-interpolative: classify the voxels, then interpolate colour and opacity: no false "
             "tissues.", {"classification": "pre"}),
        Step("Early ray termination at 0.3: each ray stops once 30 % opaque, so what lies behind the "
             "first surface is lost and the background shows through (at 0.99 nothing visible changes, "
             "and rays are cheaper).", {"termination": 0.3}),
        Step("A transfer function isolating one tissue: only the skeleton (label 13) is opaque.",
             {"tf_preset": "frog_skeleton"}),
        Step("Empty-space skipping: the heat map counts the empty macro cells (8³ voxels, min-max grid) each "
             "ray jumped over by 3D-DDA — the air around the frog costs one texture fetch per cell, not one "
             "sample per Δs; the picture with skipping is the one without.",
             {"tf_preset": "frog_skeleton", "show": "skipped_cells"}),
    )),
    "reconstruction": Story("Reconstruction on the Marschner-Lobb signal", (
        Step("The Marschner-Lobb test signal at 41³ with a band at 0.5: ripples near the Nyquist limit, "
             "trilinear reconstruction.", dict(_ML_STORY)),
        Step("Nearest-neighbour reconstruction: every voxel a box.", _ML_STORY | {"reconstruction": "nearest"}),
        Step("Several bands with a colour map (post-interpolative): the transfer function's own high "
             "frequencies need fine steps.", _ML_STORY | {"tf_preset": "bands"}),
        Step("Back-to-front compositing gives the same image (no early termination possible).",
             _ML_STORY | {"tf_preset": "bands", "compositing": "back_to_front"}),
        Step("A synthetic field: a faint shell at 0.45 around Gaussian blobs at 0.75-1.0.",
             {"volume": "synthetic", "resolution": 64, "tf_preset": "layers", "classification": "post"}),
    )),
}
