# ruff: noqa: E501  (LaTeX display formulas read best on one line)
"""The bidirectional demo's notes: subpaths, the strategies (s, t), their contributions, MIS weights."""

NOTES = r"""
**Why** (lecture section 6, the end of path tracing): a path tracer finds light by chance — a BSDF ray that hits it,
or a shadow ray from the current vertex (next-event estimation). When the light faces the ceiling, every path that
reaches the eye from the floor must pass through the small bright patch over the light: the path tracer hits it
rarely, and its image is noisy. **Bidirectional path tracing** traces a path from the light too, and "for each
vertex on the camera path, checks visibility to each vertex on the light path".

**Subpaths.** A light subpath $y_0, y_1, \dots$ starts on the light ($p_A = 1/A$), leaves by $\cos\theta/\pi$ and
bounces by BSDF sampling; a camera subpath $z_0 = $ eye, $z_1, \dots$ is the path tracer's. Joining $s$ light and
$t$ camera vertices with one shadow ray gives a path of $k = s + t - 1$ scene vertices (strategy $(s, t)$):

$$C_{s,t} = \alpha_{s-1}\, f(y_{s-1})\, G(y_{s-1}, z_{t-1})\, V(y_{s-1}, z_{t-1})\, f(z_{t-1})\, \beta_{t-1}, \qquad G(x, y) = \frac{|\cos\theta_x|\,|\cos\theta_y|}{|x - y|^2}$$

with $\alpha_0 = L_e A$, $\alpha_1 = \pi \alpha_0$, $\alpha_{j+1} = \alpha_j f \cos\theta / p_\omega$ and $\beta$ the camera throughput;
$s = 0$ is a camera path that hits the light ($C = \beta L_e$), $s = 1$ is next-event estimation.

**Multiple importance sampling.** All $k$ strategies estimate the same paths; each path gets the weight

$$w_s(\bar x) = \frac{p_s(\bar x)^2}{\sum_i p_i(\bar x)^2}, \qquad p_i = \prod_{j < i} p_L(x_j) \prod_{j \ge i} p_E(x_j)$$

(the power heuristic; balance: exponent 1), with $p_L$, $p_E$ the area densities with which the light and the
camera subpath make each vertex, e.g. $p_L(x_j) = p_\omega(x_{j-1}\!: x_{j-2} \to x_j)\, |\cos\theta_j| / |x_j - x_{j-1}|^2$.
Since $\sum_s w_s = 1$, the weighted strategy images **sum to the image** (the *strategies* view, as in Veach's
thesis); unweighted, each is on its own an estimate of all paths of its length. Restricting $i \le 1$ gives
exactly the path tracer with NEE and MIS (the *compare* view, same $N$).

**Mirrors** (the *caustic* scene: the light faces a mirror tray that throws it onto the ceiling). A mirror's
BSDF is a delta, so no connection may end on a mirror vertex $x_j$: the strategies $i = j$ and $i = j + 1$ have
$p_i = 0$. Every other strategy samples the vertex after the mirror by that same delta (from the light side if
$i \ge j + 2$, from the eye's if $i \le j - 1$), so it cancels in $p_i / p_s$: it is set to 1 in $p_L$, $p_E$
(Veach 10.3.5). The ceiling's caustic, $L\,S\,D\,E$, has no strategy with $t \ge 2$ but $s = 0$ — the path
tracer's own; only light tracing ($t = 1$) would resolve it. The room it lights, $L\,S\,D\,D\,E$, is made by
$s = 3, t = 2$: the light subpath's ceiling vertex joined to the camera's first vertex.

**Equal time** (*compare*, `compare_at = time`). A BDPT sample costs $r = t_\mathrm{BDPT} / t_\mathrm{path}$ path
tracer samples, so at equal time the path tracer gets $N_\mathrm{path} = \mathrm{round}(N r)$ and its RMSE falls by
$\sqrt r$: BDPT wins at equal time only if its RMSE at equal $N$ is more than $\sqrt r$ times lower. The window
measures $r$ from both estimates' pass timings on its GPU; pictures (`cglab shot`, goldens) use the fixed $r = 2.0$,
the median measured on llvmpipe in the default scene (1.3 … 2.4 over runs on a shared CPU; 1.6 in the caustic).

**RMSE.** Both are unbiased, so the error against the converged image is noise: $\mathrm{RMSE} \approx \sqrt{\overline{s^2}/N}$.
The strategies with $t = 1$ (light tracing, which splats to other pixels) are not used here; the weights sum to 1 over the others.
Paths are cut at $k$ vertices: in the furnace (albedo 0.5, emission 0.5) $L = \sum_{j<k} 0.5^j = 1 - 0.5^k$.
"""
