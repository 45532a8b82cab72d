#version 330 core
// The 2D Metropolis views on one colour scale: mode 0 the target density f(x)/Z at the pixel's
// point x of [-span, span]^2; mode 1 the chains' histogram as a density, count / (N dA).
#include "metropolis.glsl"
#include "inferno.glsl"
uniform int u_mode;
uniform float u_span;
uniform float u_log_z;      // log Z, Z = sum_k w_k 2 pi s_k^2
uniform float u_scale;      // 1 / (the density shown brightest)
uniform sampler2D u_hist;   // counts, row 0 at y = -span
uniform int u_bins;
uniform float u_norm;       // 1 / (N dA)
in vec2 v_uv;
out vec4 f_color;
void main() {
    float d;
    if (u_mode == 0) {
        vec2 x = (v_uv * 2.0 - 1.0) * u_span;
        d = exp(log_target(x) - u_log_z);                          // f(x) / Z
    } else {
        ivec2 b = clamp(ivec2(floor(v_uv * float(u_bins))), ivec2(0), ivec2(u_bins - 1));
        d = texelFetch(u_hist, b, 0).r * u_norm;                   // count / (N dA)
    }
    f_color = vec4(inferno(clamp(d * u_scale, 0.0, 1.0)), 1.0);
}
