#version 330 core
// GPU ray casting: one ray per pixel centre, clipped to the volume's box, sampled every Δs,
// classified, composited front-to-back (with early ray termination and empty-space skipping) or
// back-to-front.
#include "volume.glsl"
#include "skip.glsl"

const int MAX_STEPS = 4096;

uniform mat4 u_inv_view_proj;  // (P V)^-1
uniform vec3 u_eye;            // V^-1 (0, 0, 0, 1)
uniform vec4 u_viewport;       // x, y, w, h of the view in window pixels
uniform vec3 u_box_min;
uniform vec3 u_box_max;
uniform int u_compositing;     // 0: front-to-back, 1: back-to-front
uniform float u_termination;   // front-to-back stops once the accumulated opacity reaches this
uniform int u_shading;
uniform vec3 u_background;
uniform int u_skipping;        // 1: walk the macro cells and skip the empty ones (front-to-back)
uniform int u_show;            // 0: the volume, 1: macro cells skipped per ray (heat), 2: the same, raw count
uniform float u_show_max;      // the count shown white in the heat view

out vec4 f_color;

// The sample k of a ray: position t_k = t_entry + (k + 1/2) Δs, its classified colour and
// (corrected) opacity, shaded if asked.
vec4 ray_sample(vec3 dir, float t_entry, int k) {
    vec3 p = u_eye + (t_entry + (float(k) + 0.5) * u_step) * dir;
    vec3 tc = (p - u_box_min) / (u_box_max - u_box_min);
    vec4 s = classify_sample(tc);
    if (u_opacity_correction == 1) {
        s.a = opacity_correction(s.a);
    }
    if (u_shading == 1 && s.a > 0.0) {  // a transparent sample adds nothing: no gradient for it
        s.rgb = shade(s.rgb, gradient(tc), dir);
    }
    return s;
}

// C_dst <- C_dst + (1 - a_dst) a c,  a_dst <- a_dst + (1 - a_dst) a
void over(vec4 s, inout vec3 C, inout float A) {
    float weight = (1.0 - A) * s.a;
    C += weight * s.rgb;
    A += weight;
}

vec3 heat(float x) {  // black -> red -> yellow -> white, as viewer/compare.heat_map
    x = clamp(x, 0.0, 1.0);
    return clamp(vec3(3.0 * x, 3.0 * x - 1.0, 3.0 * x - 2.0), 0.0, 1.0);
}

void main() {
    // the ray through this pixel's centre: NDC -> near plane through (P V)^-1, from the eye
    vec2 ndc = 2.0 * (gl_FragCoord.xy - u_viewport.xy) / u_viewport.zw - 1.0;
    vec4 near = u_inv_view_proj * vec4(ndc, -1.0, 1.0);
    vec3 dir = normalize(near.xyz / near.w - u_eye);

    vec2 t = ray_box(u_eye, dir, u_box_min, u_box_max);
    int n = t.y > t.x ? int(ceil((t.y - t.x) / u_step - 0.5)) : 0;
    n = clamp(n, 0, MAX_STEPS);

    vec3 C = vec3(0.0);  // composited colour (premultiplied by its opacity)
    float A = 0.0;       // composited opacity
    int k = 0;           // the next sample
    int skipped = 0;     // empty macro cells skipped
    if (u_compositing == 0) {
        if (n > 0 && (u_skipping == 1 || u_show != 0)) {
            // walk the macro cells; in an empty one jump to its first sample past t_out,
            // k_end = ceil((t_out - t_entry) / Δs - 1/2), else take its samples as below
            Walk w = walk_start(u_eye, dir, u_box_min, t.x);
            int cells = u_macro_res.x + u_macro_res.y + u_macro_res.z + 3;
            for (int m = 0; m < cells; ++m) {
                if (k >= n || A >= u_termination) break;
                int k_end = min(n, int(ceil((walk_exit(w) - t.x) / u_step - 0.5)));
                if (walk_empty(w)) {
                    k = max(k, k_end);
                    skipped += 1;
                } else {
                    for (; k < k_end; ++k) {
                        if (A >= u_termination) break;  // early ray termination
                        over(ray_sample(dir, t.x, k), C, A);
                    }
                }
                if (!walk_next(w)) break;
            }
        }
        for (; k < n; ++k) {  // every sample without skipping (with it: any the walk left at the exit)
            if (A >= u_termination) break;          // early ray termination
            over(ray_sample(dir, t.x, k), C, A);
        }
    } else {
        for (int i = 0; i < n; ++i) {
            vec4 s = ray_sample(dir, t.x, n - 1 - i);
            C = (1.0 - s.a) * C + s.a * s.rgb;      // C_dst <- (1 - a) C_dst + a c
            A = (1.0 - s.a) * A + s.a;
        }
    }
    if (u_show == 2) {
        f_color = vec4(float(skipped), float(n), 0.0, 1.0);
    } else if (u_show == 1) {
        f_color = vec4(n > 0 ? heat(float(skipped) / u_show_max) : u_background, 1.0);
    } else {
        f_color = vec4(clamp(C + (1.0 - A) * u_background, 0.0, 1.0), 1.0);
    }
}
