#version 330 core
// Bidirectional path tracing (lecture section 6: "for each vertex on the camera path, check visibility
// to each vertex on the light path"; Veach 1997, ch. 10), accumulated progressively as path_tracing's
// trace.frag does (ping-pong running means of L and L^2; B = u_batch samples a pass, N = u_count + B).
// A sample traces a light subpath y_0 .. y_{s-1} (y_0 uniform on the lights, p_A = 1/A, then cos/pi
// emission and BSDF sampling) and a camera subpath z_0 = eye, z_1 .. ; every strategy (s, t) with
// t >= 2 camera vertices and k = s + t - 1 <= u_max_length scene vertices joins them:
//   s = 0: z_{t-1} is on a light:            C = beta_z L_e
//   s = 1: a fresh point y on the light:     C = beta_z f(z) L_e G(z, y) V(z, y) A
//   s >= 2: the light subpath's y_{s-1}:     C = alpha_y f(y) G(y, z) V(y, z) f(z) beta_z
// weighted by w_s = p_s^b / sum_i p_i^b over the strategies i <= min(k - 1, u_s_max) (b = 2: the power
// heuristic, 1: the balance heuristic; uniform: 1 / #{p_i > 0}), with p_i the area density of the whole
// path when its first i vertices come from the light, computed as ratios p_{i+1} / p_i = pl[i] / pe[i] from
// densities stored with each subpath vertex (Veach 10.2; pbrt's MISWeight) — the CPU reference evaluates
// the products themselves. u_s_max = 1 is path tracing with NEE and MIS. A mirror vertex is a delta: the
// strategies whose connection ends on it are skipped (p_i = 0), and the density of the vertex it sends a
// subpath to is 1 on every other strategy (the same delta cancels in the ratios; Veach 10.3.5, pbrt).
#include "path_tracing/scene.glsl"
#include "path_tracing/material.glsl"
#include "path_tracing/random.glsl"

const int MAXV = 9;
uniform sampler2D u_prev_mean;
uniform sampler2D u_prev_sq;
uniform float u_count;
uniform int u_batch;
uniform uint u_seed;
uniform mat4 u_inv_vp;
uniform vec3 u_eye;
uniform vec2 u_size;
uniform int u_max_length;    // k: scene vertices of the longest path (<= 8)
uniform int u_s_max;         // strategies with at most this many light vertices
uniform int u_heuristic;     // 0 power, 1 balance, 2 uniform
uniform ivec2 u_only;        // (s, t): only this strategy's contribution; (-1, -1): all
uniform bool u_weighted;     // false: the strategy's unweighted C_{s,t}

layout(location = 0) out vec4 out_mean;
layout(location = 1) out vec4 out_sq;

vec3 lp[MAXV]; vec3 ln[MAXV]; int lm[MAXV]; vec3 la[MAXV]; int nl;     // the light subpath
vec3 cp[MAXV]; vec3 cn[MAXV]; int cm[MAXV]; vec3 cb[MAXV]; vec3 ce[MAXV]; // the camera subpath (cp[0] = eye)
// Area densities of each subpath vertex: made from its own side (lpl, cpe) and from the other (lpe, cpl:
// known once the next two vertices are); on the whole path x_0 .. x_{k-1} they become pl[j] and pe[j].
float lpl[MAXV]; float lpe[MAXV]; float cpe[MAXV]; float cpl[MAXV];
float pl[MAXV]; float pe[MAXV]; bool pd[MAXV];  // pd[j]: x_j is a mirror

vec3 side(vec3 n, vec3 w) { return dot(n, w) > 0.0 ? n : -n; }

// The area density of `to` (normal nt) when it is sampled at `at` (normal na, material m) coming from
// `from`: p_w(w_i) |cos theta_to| / |to - at|^2; 1 when `at` is a mirror (the delta's stand-in).
float pdf_to(vec3 from, vec3 at, vec3 na, int m, vec3 to, vec3 nt) {
    if (u_kind[m] == MIRROR) return 1.0;
    vec3 wo = normalize(from - at);
    vec3 d = to - at;
    float d2 = dot(d, d);
    vec3 wi = d * inversesqrt(d2);
    return brdf_pdf(m, side(na, wo), wo, wi) * abs(dot(nt, wi)) / d2;
}

// The density of `to` when the light at y (emitting normal ny) sends it by cos / pi.
float pdf_emit(vec3 y, vec3 ny, vec3 to, vec3 nt) {
    vec3 d = to - y;
    float d2 = dot(d, d);
    vec3 wi = d * inversesqrt(d2);
    return max(dot(ny, wi), 0.0) / PI * abs(dot(nt, wi)) / d2;
}

// pl[j], pe[j] of strategy (s, c + 1) from the subpaths' stored densities; the caller then sets the
// four around the connection (pl[s], pl[s+1], pe[s-1], pe[s-2]).
void fill(int s, int c) {
    int k = s + c;
    for (int j = 0; j < s; ++j) { pl[j] = lpl[j]; pe[j] = lpe[j]; pd[j] = j > 0 && u_kind[lm[j]] == MIRROR; }
    for (int j = s; j < k; ++j) { pe[j] = cpe[k - j]; pl[j] = cpl[k - j]; pd[j] = u_kind[cm[k - j]] == MIRROR; }
}

// The MIS weight of strategy s on a path of k vertices: 1 / sum_i (p_i / p_s)^b over i <= min(k-1, u_s_max),
// with p_{i+1} / p_i = pl[i] / pe[i] (the ratio form of p_i = prod_{j<i} pl[j] prod_{j>=i} pe[j]).
float mis_weight(int s, int k) {
    int top = min(k - 1, u_s_max);
    float b = u_heuristic == 0 ? 2.0 : 1.0;
    float sum = 1.0;
    float up = 1.0;     // p_i / p_s for i > s: more vertices from the light
    for (int i = s + 1; i <= top; ++i) {
        up = min(up * pl[i - 1] / pe[i - 1], 1e15);
        if (pd[i - 1] || pd[i]) continue;                              // a connection on a mirror
        sum += u_heuristic == 2 ? (up > 0.0 ? 1.0 : 0.0) : pow(up, b);
    }
    float down = 1.0;   // p_i / p_s for i < s: fewer
    for (int i = s - 1; i >= 0; --i) {
        down = min(down * pe[i] / pl[i], 1e15);
        if ((i > 0 && pd[i - 1]) || pd[i]) continue;
        sum += u_heuristic == 2 ? (down > 0.0 ? 1.0 : 0.0) : pow(down, b);
    }
    return 1.0 / sum;
}

bool wanted(int s, int t) {
    return u_only.x < 0 || (u_only.x == s && u_only.y == t);
}

vec3 weighted(vec3 c, int s, int k) {
    if (!u_weighted) return c;
    return c * mis_weight(s, k);
}

void light_subpath(inout uint rng) {
    vec3 n, le;
    vec3 y = sample_emitter(vec3(rand2(rng), rand(rng)), n, le);
    vec2 u = rand2(rng);
    nl = 1;
    lp[0] = y; ln[0] = n; lm[0] = 0; la[0] = le * u_emit_area; lpl[0] = 1.0 / u_emit_area;
    vec3 beta = la[0] * PI;                                           // L_e cos / (p_A cos / pi)
    vec3 d = about(n, sqrt(max(0.0, 1.0 - u.x)), 2.0 * PI * u.y);    // cos-weighted emission
    vec3 o = y + n * 1e-5;
    for (int j = 1; j < u_max_length - 1; ++j) {
        Hit h = intersect(o, d, 0.0, BIG);
        if (h.id < 0) break;
        lp[j] = h.p; ln[j] = h.n; lm[j] = h.mat; la[j] = beta; nl = j + 1;
        lpl[j] = j == 1 ? pdf_emit(lp[0], ln[0], h.p, h.n) : pdf_to(lp[j - 2], lp[j - 1], ln[j - 1], lm[j - 1], h.p, h.n);
        if (j >= 2) lpe[j - 2] = pdf_to(h.p, lp[j - 1], ln[j - 1], lm[j - 1], lp[j - 2], ln[j - 2]);
        if (j == u_max_length - 2) break;
        vec3 wo = -d;
        float pdf;
        vec3 w;
        vec3 wi = brdf_sample(h.mat, side(h.n, wo), wo, rand2(rng), pdf, w);
        if (all(equal(w, vec3(0.0)))) break;
        beta *= w;
        o = h.p + side(h.n, wi) * 1e-5;
        d = wi;
    }
}

vec3 sample_bdpt(vec3 d, inout uint rng) {
    nl = 0;
    if (u_s_max >= 2 && u_max_length >= 3) light_subpath(rng);
    vec3 L = vec3(0.0);
    vec3 o = u_eye;
    vec3 beta = vec3(1.0);
    cp[0] = u_eye;
    for (int c = 1; c <= u_max_length; ++c) {
        Hit h = intersect(o, d, 0.0, BIG);
        if (h.id < 0) break;
        cp[c] = h.p; cn[c] = h.n; cm[c] = h.mat; cb[c] = beta; ce[c] = emitted(h, d);
        cpe[c] = c == 1 ? 1.0 : pdf_to(cp[c - 2], cp[c - 1], cn[c - 1], cm[c - 1], h.p, h.n);
        if (c >= 3) cpl[c - 2] = pdf_to(h.p, cp[c - 1], cn[c - 1], cm[c - 1], cp[c - 2], cn[c - 2]);
        vec3 wo = -d;
        vec3 n = side(h.n, wo);
        vec3 x = h.p + n * 1e-5;
        if (any(greaterThan(ce[c], vec3(0.0))) && wanted(0, c + 1)) {        // s = 0
            fill(0, c);
            pl[0] = 1.0 / u_emit_area;
            if (c >= 2) pl[1] = pdf_emit(h.p, h.n, cp[c - 1], cn[c - 1]);
            L += weighted(beta * ce[c], 0, c);
        }
        vec3 u3 = vec3(rand2(rng), rand(rng));
        if (c < u_max_length && u_s_max >= 1 && u_kind[h.mat] != MIRROR && wanted(1, c + 1)) {   // s = 1
            vec3 ny, le;
            vec3 y = sample_emitter(u3, ny, le);
            vec3 to = y - x;
            float d2 = dot(to, to);
            vec3 wi = to * inversesqrt(d2);
            float cos_y = -dot(ny, wi);
            float cos_z = dot(n, wi);
            if (cos_y > 0.0 && cos_z > 0.0 && visible(x, y)) {
                fill(1, c);
                pl[0] = 1.0 / u_emit_area;
                pl[1] = pdf_emit(y, ny, h.p, h.n);
                if (c >= 2) pl[2] = pdf_to(y, h.p, h.n, h.mat, cp[c - 1], cn[c - 1]);
                pe[0] = pdf_to(cp[c - 1], h.p, h.n, h.mat, y, ny);
                L += weighted(beta * brdf(h.mat, n, wo, wi) * le * cos_z * cos_y / d2 * u_emit_area, 1, c + 1);
            }
        }
        for (int s = 2; s <= min(u_s_max, u_max_length - c); ++s) {          // s >= 2
            if (s > nl || !wanted(s, c + 1) || u_kind[h.mat] == MIRROR) continue;
            int i = s - 1;
            vec3 to = lp[i] - x;
            float d2 = dot(to, to);
            vec3 wi = to * inversesqrt(d2);
            vec3 wy = normalize(lp[i - 1] - lp[i]);
            vec3 ny = side(ln[i], wy);
            float cos_y = -dot(ny, wi);
            float cos_z = dot(n, wi);
            if (cos_y <= 0.0 || cos_z <= 0.0 || u_kind[lm[i]] == MIRROR) continue;
            vec3 fy = brdf(lm[i], ny, wy, -wi);
            vec3 fz = brdf(h.mat, n, wo, wi);
            if (visible(x, lp[i] + ny * 1e-5)) {
                fill(s, c);
                pl[s] = pdf_to(lp[i - 1], lp[i], ln[i], lm[i], h.p, h.n);
                if (c >= 2) pl[s + 1] = pdf_to(lp[i], h.p, h.n, h.mat, cp[c - 1], cn[c - 1]);
                pe[s - 1] = pdf_to(cp[c - 1], h.p, h.n, h.mat, lp[i], ln[i]);
                pe[s - 2] = pdf_to(h.p, lp[i], ln[i], lm[i], lp[i - 1], ln[i - 1]);
                L += weighted(la[i] * fy * (cos_y * cos_z / d2) * fz * beta, s, s + c);
            }
        }
        if (c == u_max_length) break;
        float pdf;
        vec3 w;
        vec3 wi = brdf_sample(h.mat, n, wo, rand2(rng), pdf, w);
        if (all(equal(w, vec3(0.0)))) break;
        beta *= w;
        o = h.p + side(h.n, wi) * 1e-5;
        d = wi;
    }
    return L;
}

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    vec3 sum = vec3(0.0);
    vec3 sum_sq = vec3(0.0);
    for (int k = 0; k < u_batch; ++k) {
        uint rng = sample_state(uvec2(pixel), u_seed, uint(u_count) + uint(k));
        vec2 ndc = (vec2(pixel) + rand2(rng)) / u_size * 2.0 - 1.0;
        vec4 q = u_inv_vp * vec4(ndc, -1.0, 1.0);
        vec3 L = sample_bdpt(normalize(q.xyz / q.w - u_eye), rng);
        sum += L;
        sum_sq += L * L;
    }
    float n = u_count + float(u_batch);
    float w = float(u_batch) / n;
    vec4 prev = texelFetch(u_prev_mean, pixel, 0);
    vec4 prev_sq = texelFetch(u_prev_sq, pixel, 0);
    out_mean = vec4(mix(prev.rgb, sum / float(u_batch), w), n);
    out_sq = vec4(mix(prev_sq.rgb, sum_sq / float(u_batch), w), 1.0);
}
