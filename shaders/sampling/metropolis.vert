#version 330 core
// Transform feedback: one Metropolis-Hastings chain per vertex (chain = gl_VertexID), 8 steps a
// pass; the next pass continues from the last state this one wrote (ping-pong buffers).
//   X' = mutate(X) = X + delta + sigma z   (z: Box-Muller; delta = drift sigma along +x)
//   a  = accept(X, X') = min(1, f(X') T(X'->X) / (f(X) T(X->X')))
//   if (random() < a) X = X';  record(X)
#include "metropolis.glsl"
uniform int u_seed;
uniform int u_step0;    // the step number of this pass's first step (1, 9, 17, ...)
uniform int u_last;     // the chain's last step: later ones keep X
uniform int u_kind;     // 0 symmetric (Metropolis), 1 drifted with the Hastings ratio, 2 drifted without it
uniform float u_drift;
in vec2 in_x;
in float in_acc;   // mutations accepted so far
in float in_width;
out vec4 out_x01;
out vec4 out_x23;
out vec4 out_x45;
out vec4 out_x67;
out float out_acc;

void main() {
    uint chain = uint(gl_VertexID);
    uint seed = uint(u_seed);
    float sigma = in_width;
    vec2 delta = u_kind == 0 ? vec2(0.0) : vec2(u_drift * sigma, 0.0);
    if (u_dim == 1) delta.y = 0.0;
    vec2 x = in_x;
    float lf = log_target(x);
    vec2 xs[8];
    float acc = in_acc;
    for (int i = 0; i < 8; ++i) {
        int t = u_step0 + i;
        if (t <= u_last) {
            float u0 = 1.0 - random_uniform(seed, chain, t, 0);
            float u1 = random_uniform(seed, chain, t, 1);
            float rho = sqrt(-2.0 * log(u0));
            vec2 z = rho * vec2(cos(2.0 * MH_PI * u1), sin(2.0 * MH_PI * u1));
            if (u_dim == 1) z.y = 0.0;
            vec2 x_new = x + delta + sigma * z;                             // X' = mutate(X)
            float lf_new = log_target(x_new);
            float log_a = lf_new - lf;
            if (u_kind == 1) log_a += -2.0 * dot(x_new - x, delta) / (sigma * sigma);  // T(X'->X)/T(X->X')
            float a = exp(min(log_a, 0.0));                                 // a = accept(X, X')
            if (random_uniform(seed, chain, t, 2) < a) {                    // if (random() < a) X = X'
                x = x_new;
                lf = lf_new;
                acc += 1.0;
            }
        }
        xs[i] = x;                                                          // record(X)
    }
    out_x01 = vec4(xs[0], xs[1]);
    out_x23 = vec4(xs[2], xs[3]);
    out_x45 = vec4(xs[4], xs[5]);
    out_x67 = vec4(xs[6], xs[7]);
    out_acc = acc;
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}
