// The photon-mapping scene (demos/photon_mapping/scene.py, line for line): a box [-1, 1]^3 with five
// one-sided walls (open front z = +1), a square light in the ceiling, a specular sphere (glass or
// mirror) and a white Lambert sphere; the PCG random numbers both sides share are common/random.glsl's.
const float EPS = 1e-4;
const float IOR = 1.5;
const float LIGHT_HALF = 0.25;
const vec2 LIGHT_CENTRE = vec2(0.0, -0.15);
const vec3 WHITE = vec3(0.73);
const int ID_SPECULAR = 5;
const int ID_DIFFUSE = 6;
const int ID_LIGHT = 7;
const vec3 S0_CENTRE = vec3(0.38, -0.32, 0.22);
const float S0_RADIUS = 0.3;
const vec3 S1_CENTRE = vec3(-0.45, -0.65, -0.35);
const float S1_RADIUS = 0.35;
const float PI = 3.14159265358979;

uniform bool u_spheres = true;   // false: the empty box (the flat-patch check)
uniform bool u_glass = true;     // the specular sphere: glass (true) or a mirror

#include "common/random.glsl"

int wall_axis(int k) { return k < 2 ? 1 : (k == 2 ? 2 : 0); }
float wall_plane(int k) { return (k == 1 || k == 4) ? 1.0 : -1.0; }
float wall_sign(int k) { return (k == 1 || k == 4) ? -1.0 : 1.0; }

vec3 albedo(int id) {
    if (id == 3) return vec3(0.63, 0.065, 0.05);
    if (id == 4) return vec3(0.14, 0.45, 0.091);
    if (id >= 0 && id <= 2) return WHITE;
    if (id == ID_DIFFUSE) return WHITE;
    return vec3(0.0);
}

bool sphere_hit(vec3 o, vec3 d, vec3 c, float r, float best, out float t) {
    vec3 oc = o - c;
    float b = dot(oc, d);
    float cc = dot(oc, oc) - r * r;
    float disc = b * b - cc;
    float sq = sqrt(max(disc, 0.0));
    float t0 = -b - sq;
    float t1 = -b + sq;
    t = t0 > EPS ? t0 : t1;
    return disc > 0.0 && t > EPS && t < best;
}

// The nearest hit: returns the surface id (-1: none), its distance and normal (inward for walls,
// outward for spheres), as scene.intersect.
int intersect(vec3 o, vec3 d, out float t_hit, out vec3 n) {
    float best = 1e30;
    int id = -1;
    for (int k = 0; k < 5; ++k) {
        int a = wall_axis(k);
        float t = (wall_plane(k) - o[a]) / d[a];
        vec3 p = o + t * d;
        int a1 = a == 0 ? 1 : 0;
        int a2 = a == 2 ? 1 : 2;
        bool inside = abs(p[a1]) <= 1.0 && abs(p[a2]) <= 1.0;
        if (d[a] * wall_sign(k) < 0.0 && t > 0.0 && inside && t < best) { best = t; id = k; }
    }
    float t;
    if (u_spheres) {
        if (sphere_hit(o, d, S0_CENTRE, S0_RADIUS, best, t)) { best = t; id = ID_SPECULAR; }
        if (sphere_hit(o, d, S1_CENTRE, S1_RADIUS, best, t)) { best = t; id = ID_DIFFUSE; }
    }
    t_hit = best;
    vec3 p = o + (id >= 0 ? best : 0.0) * d;
    n = vec3(0.0);
    if (id >= 0 && id < 5) n[wall_axis(id)] = wall_sign(id);
    if (id == ID_SPECULAR) n = (p - S0_CENTRE) / S0_RADIUS;
    if (id == ID_DIFFUSE) n = (p - S1_CENTRE) / S1_RADIUS;
    if (id == 1 && abs(p.x - LIGHT_CENTRE.x) <= LIGHT_HALF && abs(p.z - LIGHT_CENTRE.y) <= LIGHT_HALF) {
        id = ID_LIGHT;
        n = vec3(0.0, -1.0, 0.0);
    }
    return id;
}

// Duff et al.'s branchless basis and a cosine-weighted direction about n (scene.cosine_direction).
vec3 cosine_direction(vec3 n, float u1, float u2) {
    float sgn = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (sgn + n.z);
    float b = n.x * n.y * a;
    vec3 t = vec3(1.0 + sgn * n.x * n.x * a, sgn * b, -sgn * n.x);
    vec3 bt = vec3(b, sgn + n.y * n.y * a, -n.y);
    float r = sqrt(u1);
    float phi = 2.0 * PI * u2;
    return r * cos(phi) * t + r * sin(phi) * bt + sqrt(max(1.0 - u1, 0.0)) * n;
}

// Mirror, or glass with Schlick's Fresnel choosing by u (scene.specular_bounce).
vec3 specular_bounce(vec3 d, vec3 n, float u) {
    float cos_dn = dot(d, n);
    vec3 refl = d - 2.0 * cos_dn * n;
    if (!u_glass) return refl;
    bool entering = cos_dn < 0.0;
    vec3 nf = entering ? n : -n;
    float eta = entering ? 1.0 / IOR : IOR;
    float cosi = -dot(d, nf);
    float k = 1.0 - eta * eta * (1.0 - cosi * cosi);
    float cost = sqrt(max(k, 0.0));
    float c = entering ? cosi : cost;
    float f0 = ((IOR - 1.0) / (IOR + 1.0)) * ((IOR - 1.0) / (IOR + 1.0));
    float fresnel = f0 + (1.0 - f0) * pow(1.0 - c, 5.0);
    vec3 refr = eta * d + (eta * cosi - cost) * nf;
    vec3 outd = (k < 0.0 || u < fresnel) ? refl : refr;
    return normalize(outd);
}
