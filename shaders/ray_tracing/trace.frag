#version 330 core
// A Whitted-style ray tracer in one fragment shader (lecture 5): a primary ray through this pixel's
// centre, the nearest hit (intersect.glsl), ambient + Lambert + Phong shading, a shadow ray towards
// the light, and up to u_bounces mirror reflections. CPU twin: demos/ray_tracing/reference.py.
#include "intersect.glsl"

// 1: the program of u_show 7 and 8 (rays given per pixel). A compile-time switch: llvmpipe runs the
// code after a `return` for every pixel (masked), so the other programs leave it out.
#ifndef GIVEN_RAYS
#define GIVEN_RAYS 0
#endif

uniform mat4 u_inv_view_proj;  // (P V)^-1
uniform vec3 u_eye;            // the focal point V^-1 (0, 0, 0, 1)
uniform vec4 u_viewport;       // x, y, w, h of the view in window pixels
uniform int u_show;            // 0 shaded, 1 normals, 2 depth, 3 triangle tests, 4 triangle id,
                               // 5 raw hit (t, id, b1, b2), 6 raw tests (count, 0, 0, 1),
                               // 7 edge-aimed rays, 8 raw given rays (t, id, leak label, tests)
uniform int u_bounces;
uniform int u_shadows;
uniform vec3 u_light;
uniform float u_ambient;
uniform float u_specular;
uniform float u_shininess;
uniform float u_reflectance;
uniform vec2 u_depth_range;    // t shown white .. black in the depth view
uniform float u_tests_scale;   // the brute-force count (white in the tests view)
// rays given per pixel (u_show 7 and 8; texel (x, y) = the view's pixel (x, y), bottom row first):
uniform sampler2D u_ray_origins;  // RGBA32F: origin, t_max (0: none)
uniform sampler2D u_ray_dirs;     // RGBA32F: unit direction, distance to the point it is aimed at (0: not aimed)
uniform float u_ray_t_min;

out vec4 f_color;

const float OFFSET = 1e-3;     // secondary rays start off the surface (reference.py: OFFSET)
const float T_MIN = 1e-4;      // and ignore hits closer than this (reference.py: T_MIN)
const vec3 BG_LOW = vec3(0.07, 0.08, 0.10);
const vec3 BG_HIGH = vec3(0.20, 0.25, 0.34);
const float LEAK_TOL = 1e-4;   // an aimed ray may stop this much (relative) behind its point (edges.py: LEAK_TOL)
const vec3 LEAK_FAR = vec3(1.0, 0.0, 1.0);   // an aimed ray that went through and saw the far side
const vec3 LEAK_NONE = vec3(0.0, 1.0, 1.0);  // ... and saw nothing (edges.py: LEAK_COLORS)

vec3 background(vec3 d) {
    return mix(BG_LOW, BG_HIGH, clamp(0.5 + 0.5 * d.y, 0.0, 1.0));
}

// the geometric normal (e1 x e2), flipped to face the incoming ray
vec3 facing_normal(int id, vec3 d) {
    vec3 p0 = tri_vertex(id, 0);
    vec3 n = normalize(cross(tri_vertex(id, 1) - p0, tri_vertex(id, 2) - p0));
    return dot(n, d) > 0.0 ? -n : n;
}

// I = k_a c + V (c max(N.L, 0) + k_s max(R.E, 0)^n), R = 2 (N.L) N - L
vec3 phong(vec3 c, vec3 n, vec3 l, vec3 e, float visible) {
    float ndl = dot(n, l);
    vec3 r = 2.0 * ndl * n - l;
    float spec = ndl > 0.0 ? u_specular * pow(max(dot(r, e), 0.0), u_shininess) : 0.0;
    return u_ambient * c + visible * (c * max(ndl, 0.0) + vec3(spec));
}

vec3 heat(float x) {  // black -> red -> yellow -> white, as viewer/compare.heat_map
    x = clamp(x, 0.0, 1.0);
    return clamp(vec3(3.0 * x, 3.0 * x - 1.0, 3.0 * x - 2.0), 0.0, 1.0);
}

vec3 label_color(int id) {  // viewer/compare.label_colors
    uint h = (uint(id) * 2654435761u) & 0xFFFFFFu;
    vec3 rgb = vec3(float((h >> 16) & 255u), float((h >> 8) & 255u), float(h & 255u));
    return (floor(rgb / 2.0) + 96.0) / 255.0;
}

vec3 trace(vec3 o, vec3 d) {
    vec3 color = vec3(0.0);
    float weight = 1.0;
    for (int depth = 0; depth <= u_bounces; ++depth) {
        int tests = 0;
        Hit h = nearest_hit(o, d, depth == 0 ? 0.0 : T_MIN, BIG, tests);
        if (h.id < 0) {
            color += weight * background(d);
            break;
        }
        vec3 n = facing_normal(h.id, d);
        vec3 p = o + h.t * d + OFFSET * n;
        vec3 to_light = u_light - p;
        float dist = length(to_light);
        vec3 l = to_light / max(dist, 1e-30);
        float visible = 1.0;
        if (u_shadows == 1) {
            Hit s = nearest_hit(p, l, T_MIN, dist, tests);
            visible = s.id < 0 ? 1.0 : 0.0;
        }
        vec4 mat = tri_material(h.id);
        vec3 local = phong(mat.rgb, n, l, -d, visible);
        bool bounce = mat.a > 0.5 && depth < u_bounces;
        color += weight * (bounce ? 1.0 - u_reflectance : 1.0) * local;
        if (!bounce) break;
        weight *= u_reflectance;
        d = d - 2.0 * dot(d, n) * n;  // r = d - 2 (d.n) n
        o = p;
    }
    return clamp(color, 0.0, 1.0);
}

// What a ray aimed at a point of a shared edge / vertex at distance aim did (edges.py: leak_labels):
// 0 not aimed, 1 stopped at the point (or before it), 2 went through and hit something behind, 3 hit nothing.
int leak_label(Hit h, float aim) {
    if (aim <= 0.0) return 0;
    if (h.id < 0) return 3;
    return h.t <= aim * (1.0 + LEAK_TOL) ? 1 : 2;
}

float relief(int id, vec3 d) {  // grey clay, lit from a fixed direction
    return 0.3 + 0.6 * abs(dot(facing_normal(id, d), normalize(vec3(0.3, 1.0, 0.5))));
}

void main() {
    // the primary ray through this pixel's centre: from the eye towards the pixel's point on the far
    // plane, (P V)^-1 (x_ndc, y_ndc, 1, 1) — the same direction as through the near plane, but in
    // float32 q - eye loses far fewer digits when q is far from the eye (t error 7e-4 -> see checks)
    vec2 ndc = 2.0 * (gl_FragCoord.xy - u_viewport.xy) / u_viewport.zw - 1.0;
    vec4 q = u_inv_view_proj * vec4(ndc, 1.0, 1.0);
    vec3 d = normalize(q.xyz / q.w - u_eye);
    vec3 o = u_eye;
    if (u_show == 0) {
        f_color = vec4(trace(o, d), 1.0);
        return;
    }
    int tests = 0;
#if GIVEN_RAYS
    if (u_show == 7 || u_show == 8) {
        ivec2 px = ivec2(gl_FragCoord.xy - u_viewport.xy);
        vec4 ro = texelFetch(u_ray_origins, px, 0);
        vec4 rd = texelFetch(u_ray_dirs, px, 0);
        bool given = u_show == 8 || rd.w > 0.0;  // the edge view keeps the pixel's own ray where not aimed
        Hit h = given ? nearest_hit(ro.xyz, rd.xyz, u_ray_t_min, ro.w > 0.0 ? ro.w : BIG, tests)
                      : nearest_hit(o, d, 0.0, BIG, tests);
        int label = leak_label(h, rd.w);
        if (u_show == 8) {
            f_color = vec4(h.id < 0 ? -1.0 : h.t, float(h.id), float(label), float(tests));
        } else if (label >= 2) {
            f_color = vec4(label == 2 ? LEAK_FAR : LEAK_NONE, 1.0);
        } else {
            // clay shaded by what the pixel's own ray sees (an aimed ray may stop on either triangle of
            // its edge); pixels whose ray was aimed and stopped where it should are lighter
            Hit own = given ? nearest_hit(o, d, 0.0, BIG, tests) : h;
            f_color = own.id < 0 ? vec4(background(d), 1.0)
                                 : vec4(vec3((label == 1 ? 1.0 : 0.6) * relief(own.id, d)), 1.0);
        }
        return;
    }
#endif
    Hit h = nearest_hit(o, d, 0.0, BIG, tests);
    if (u_show == 5) {
        f_color = h.id < 0 ? vec4(-1.0, -1.0, 0.0, 0.0) : vec4(h.t, float(h.id), h.b1, h.b2);
    } else if (u_show == 6) {
        f_color = vec4(float(tests), 0.0, 0.0, 1.0);
    } else if (u_show == 3) {
        // the count on a log scale (white = every triangle), dimmed a little by the surface's
        // orientation so the scene stays readable even where every pixel costs the same
        float relief = h.id < 0 ? 1.0 : 0.7 + 0.3 * abs(dot(facing_normal(h.id, d), normalize(vec3(0.3, 1.0, 0.5))));
        f_color = vec4(relief * heat(log(1.0 + float(tests)) / log(1.0 + u_tests_scale)), 1.0);
    } else if (h.id < 0) {
        f_color = vec4(background(d), 1.0);
    } else if (u_show == 1) {
        f_color = vec4(0.5 + 0.5 * facing_normal(h.id, d), 1.0);
    } else if (u_show == 2) {
        float g = 1.0 - clamp((h.t - u_depth_range.x) / (u_depth_range.y - u_depth_range.x), 0.0, 1.0);
        f_color = vec4(vec3(0.1 + 0.9 * g), 1.0);
    } else {
        f_color = vec4(label_color(h.id), 1.0);
    }
}
