"""The sampling demo's notes (the lecture's formulas for discrepancy, the inversion method, the
disk and hemisphere warps and importance sampling) and its story."""

from viewer.demo import Step, Story

NOTES = r"""
**Sample sets and discrepancy.** For points $P = x_1, \dots, x_N$ in $[0,1]^2$ and the boxes
$B = \{[0, v_1] \times [0, v_2]\}$:

$$D_N(B, P) = \sup_{b \in B} \left| \frac{\#\{x_i \in b\}}{N} - \lambda(b) \right|$$

(computed exactly: the sup is reached at a box whose corner coordinates are sample coordinates,
so the $(N+1)^2$ critical boxes are checked; the yellow box attains it). Random points clump
($D \sim 1/\sqrt N$); stratified (jittered, one point per cell), the rotated grid
(a grid turned by $\arctan(1/2) \approx 26.6°$: no two samples share a row or column) and
Halton $x_i = (\Phi_2(i), \Phi_3(i))$ (radical inverses) spread evenly.

**Inversion method**: compute the CDF $P(x)$, invert it, draw a uniform $\xi$, compute
$x = P^{-1}(\xi)$. Transforming densities: $p_y(y) = (dy/dx)^{-1} p_x(x)$, and in $n$-D
$p_y(T(x)) = p_x(x)/|J_T(x)|$; polar coordinates have $|J_T| = r$, so $p(r, \theta) = r\,p(x, y)$.

**Disk.** Wrong: $r = \xi_1$, $\theta = 2\pi\xi_2$ — uniform in $(r, \theta)$, hence
$p(x, y) = 1/(2\pi r)$: samples clump at the centre (view "wrong: r = ξ₁" and its "density p·π"). Right: from
$p(x, y) = 1/\pi$, $p(r) = 2r$, $P(r) = r^2$, so $r = \sqrt{\xi_1}$, $\theta = 2\pi\xi_2$ (green).
The "density p·π" heat maps show the density divided by the uniform $1/\pi$ (colour bar: 0 to ≥ 3).

**Hemisphere.** Uniform $p(\omega) = 1/(2\pi)$, $p(\theta) = \sin\theta$, $P(\theta) = 1 - \cos\theta$:
$\theta = \cos^{-1}\xi_1$, $\phi = 2\pi\xi_2$, i.e.
$x = \cos(2\pi\xi_2)\sqrt{1-\xi_1^2}$, $y = \sin(2\pi\xi_2)\sqrt{1-\xi_1^2}$, $z = \xi_1$.
Cosine-weighted $p(\omega) = \cos\theta/\pi$: $\sin\theta = \sqrt{\xi_1}$ (the uniform disk,
lifted). Seen from above, uniform points crowd the rim; cosine-weighted ones fill the disk evenly.

**Importance sampling.** $F_N = \frac{1}{N}\sum_{i=1}^N \frac{f(X_i)}{p(X_i)}$. For
$f = \cos^m\theta$ ($\int f\,d\omega = 2\pi/(m+1)$; $m = 1$ is irradiance, $\int\cos\theta\,d\omega = \pi$)
cosine-weighted $p$ is close to $f$ and the RMS error (cyan) lies below uniform's (orange); at
$m = 1$, $f/p = \pi$ exactly: zero variance. For $f = 1 - \cos\theta$ it is a bad $p$ and the
variance grows. The grey line "∝ N^(−1/2) reference" is the $1/\sqrt N$ slope. Plot "Monte-Carlo RMS error
vs N": samples $N$ on a log scale (ticks every $4\times$), RMS error on a log scale (a line per decade).

**Metropolis sampling** (panel "metropolis"). The lecture's loop: $X = X_0$; for $i = 1..n$:
$X' = \mathrm{mutate}(X)$, $a = \mathrm{accept}(X, X')$, if $\mathrm{random}() < a$ then $X = X'$;
$\mathrm{record}(X)$. The target is only known up to its normalisation: a mixture of bumps
$f(x) = \sum_k w_k\, e^{-|x - \mu_k|^2 / (2 s_k^2)}$ (edit `bumps_1d` rows $\mu, s, w$ and
`bumps_2d` rows $\mu_x, \mu_y, s, w$). Hastings' acceptance probability

$$a(x \to x') = \min\left(1, \frac{f(x')\, T(x' \to x)}{f(x)\, T(x \to x')}\right)$$

makes $f$ stationary through detailed balance $f(x)\,T(x \to x')\,a(x \to x') = f(x')\,T(x' \to x)\,a(x' \to x)$.
Mutations $x' = x + \delta + \sigma z$, $z \sim N(0, I)$: the symmetric random walk ($\delta = 0$,
Metropolis: the $T$'s cancel, $a = \min(1, f(x')/f(x))$); the drifted walk $\delta = $ `drift`$\,\sigma$
along $+x$ with its ratio $T(x' \to x)/T(x \to x') = e^{-2\delta\cdot(x' - x)/\sigma^2}$; and the same
walk WITHOUT that ratio, which breaks detailed balance: its histogram drifts off the target (and
the χ² test rejects it). The first `burn_in` steps remember $X_0$ and are left out (greyed in
"trace of chain 0"). "acceptance rate vs proposal width σ": small steps are almost always
accepted but explore slowly; large steps are almost always refused; $\approx 0.44$ in 1D and
$0.23$ in many dimensions are the classic efficient rates (Roberts, Gelman & Gilks). The chains
run in GLSL, one per vertex of a transform-feedback pass, with counter-based random numbers the
numpy reference reproduces.
"""

STORIES = {
        "tour": Story("From sample sets to importance sampling", (
            Step("Uniform random samples: clumps and holes. The yellow box is where the count is "
                 "furthest from the area: the star discrepancy D*.",
                 {"panel": "points", "pattern": "random", "n_samples": 256}),
            Step("Stratified (jittered): one random sample per cell. Same N, much lower discrepancy.",
                 {"panel": "points", "pattern": "stratified", "n_samples": 256}),
            Step("Halton (bases 2, 3): radical inverses of the index, low discrepancy for any N.",
                 {"panel": "points", "pattern": "halton", "n_samples": 256}),
            Step("The wrong disk warp r = ξ1, θ = 2πξ2 (\"wrong: r = ξ₁\"): uniform in r, so p(x, y) = 1/(2πr) "
                 "— its density burns at the centre. \"right: r = √ξ₁\" is uniform.",
                 {"panel": "disk", "pattern": "random", "n_samples": 512}),
            Step("Uniform hemisphere θ = arccos ξ1 (\"uniform, z = ξ₁\", seen from above: crowded at the rim) vs "
                 "cosine-weighted sin θ = √ξ1 (\"cosine, sin θ = √ξ₁\": the uniform disk lifted).",
                 {"panel": "hemisphere", "pattern": "stratified", "n_samples": 400}),
            Step("Irradiance ∫ cos θ dω = π: uniform sampling converges as 1/√N (orange); "
                 "cosine-weighted sampling has f/p = π exactly — zero variance (cyan at the floor).",
                 {"panel": "convergence", "integrand": "cos_power", "power": 1.0}),
            Step("A lobe f = cos²θ: cosine-weighted p is close to f, and its error stays about 2.5× below "
                 "uniform's at every N — the same 1/√N slope, less variance.",
                 {"panel": "convergence", "integrand": "cos_power", "power": 2.0}),
            Step("A bad p: f = 1 − cos θ is largest where cos θ/π is smallest; importance sampling now "
                 "increases the variance.",
                 {"panel": "convergence", "integrand": "grazing"}),
        )),
        "metropolis": Story("Metropolis–Hastings: mutate, accept, record", (
            Step("A symmetric random walk X' = X + σz on a mixture of three bumps: accept with "
                 "a = min(1, f(X')/f(X)). After burn-in the histogram follows f/Z (yellow) in 1D and 2D.",
                 {"panel": "metropolis"}),
            Step("Start far out (X0 = −4) and keep a long burn-in: the greyed start of the trace walks in "
                 "from X0 before the chain forgets it.",
                 {"panel": "metropolis", "start": -4.0, "burn_in": 300}),
            Step("Tiny steps (σ = 0.1): nearly every mutation is accepted, but the chain crawls and the "
                 "histogram has not seen every bump yet.",
                 {"panel": "metropolis", "width": 0.1, "n_chains": 4}),
            Step("Huge steps (σ = 20): almost every mutation lands where f is tiny and is refused; the "
                 "trace sticks for long stretches (see the acceptance plot on the right).",
                 {"panel": "metropolis", "width": 20.0, "n_chains": 4}),
            Step("An asymmetric mutation: drifting by δ = 0.5σ to the right, corrected by the Hastings "
                 "ratio T(X'→X)/T(X→X') = exp(−2δ·(X'−X)/σ²): the histogram still follows f/Z.",
                 {"panel": "metropolis", "proposal": "hastings"}),
            Step("The same drift WITHOUT the Hastings ratio breaks detailed balance: the chains pile up "
                 "to the right of the target (the χ² check rejects it).",
                 {"panel": "metropolis", "proposal": "no_hastings"}),
            Step("Edit the target: one narrow bump far from the others. A chain with σ = 1 rarely jumps "
                 "between them; more chains or wider steps are needed.",
                 {"panel": "metropolis", "bumps_1d": [[-3.0, 0.3, 1.0], [2.5, 0.5, 1.0]], "width": 1.0}),
        )),
    }
