// Metropolis-Hastings on a mixture of Gaussian bumps (mirrors demos/sampling/metropolis.py).
// Target f(x) = sum_k w_k exp(-|x - mu_k|^2 / (2 s_k^2)), bumps as vec4(mu_x, mu_y, s, w)
// (1D: mu_y unused); only bumps with w > 0 are uploaded. Randomness: the PCG hash of
// (4 step + k, seed, chain), so the CPU reference draws the very same numbers.
const float MH_PI = 3.14159265358979;
uniform vec4 u_bumps[8];
uniform int u_n_bumps;
uniform int u_dim;

#include "common/random.glsl"

// uniform xi in [0, 1): draw k (0, 1: mutate; 2: accept) of step `step` of chain `chain`
float random_uniform(uint seed, uint chain, int step, int k) {
    uint h = pcg(uint(4 * step + k));
    h = pcg(h + seed);
    h = pcg(h + chain);
    return float(h >> 8u) * (1.0 / 16777216.0);
}

// log f(x) by log-sum-exp over the bumps (no underflow in the tails)
float log_target(vec2 x) {
    float t[8];
    float m = -1e30;
    for (int k = 0; k < u_n_bumps; ++k) {
        vec4 b = u_bumps[k];
        vec2 d = u_dim == 1 ? vec2(x.x - b.x, 0.0) : x - b.xy;
        t[k] = log(b.w) - dot(d, d) / (2.0 * b.z * b.z);
        m = max(m, t[k]);
    }
    float s = 0.0;
    for (int k = 0; k < u_n_bumps; ++k) s += exp(t[k] - m);
    return m + log(s);
}
