// The ray-triangle tests (lecture 5): the lecture's Möller-Trumbore and the watertight test of Woop,
// Benthin and Wald (2013), on triangles stored one per row of u_triangles. CPU twins: viewer/rays.py
// (moller_trumbore, watertight). Shared by this demo's intersect.glsl and by
// shaders/acceleration/triangle.glsl, so both demos test triangles with the very same GLSL.

uniform sampler2D u_triangles;   // RGBA32F, one row per triangle: p0, p1, p2 (w = 1), then what the demo stores

vec3 tri_vertex(int id, int k) {
    return texelFetch(u_triangles, ivec2(k, id), 0).xyz;
}

// A ray prepared for the watertight test: the axis kz of its largest direction component, kx and ky
// after it (swapped when d[kz] < 0, which keeps the winding), and the shear S = (d[kx]/d[kz],
// d[ky]/d[kz], 1/d[kz]) that turns the ray into the +z axis from its origin — both in one matrix,
// m (p - o) = (a[kx] - S.x a[kz], a[ky] - S.y a[kz], S.z a[kz]) with a = p - o (the 0 and 1 entries
// are exact, and a vertex two triangles share is transformed by the same instructions in both).
struct Ray {
    vec3 o;
    vec3 d;
    mat3 m;
};

Ray make_ray(vec3 o, vec3 d) {
    vec3 a = abs(d);
    // the first largest component, as numpy's argmax (viewer/rays.py)
    int kz = (a.x >= a.y && a.x >= a.z) ? 0 : (a.y >= a.z ? 1 : 2);
    int kx = kz == 2 ? 0 : kz + 1;
    int ky = kx == 2 ? 0 : kx + 1;
    if (d[kz] < 0.0) {
        int tmp = kx;
        kx = ky;
        ky = tmp;
    }
    mat3 m = mat3(0.0);
    m[kx] = vec3(1.0, 0.0, 0.0);  // column j of m is where axis j goes
    m[ky] = vec3(0.0, 1.0, 0.0);
    m[kz] = vec3(-d[kx] / d[kz], -d[ky] / d[kz], 1.0 / d[kz]);
    return Ray(o, d, m);
}

// o + t d = (1 - b1 - b2) p0 + b1 p1 + b2 p2 by Cramer's rule, in the efficient form
// [t, b1, b2] = 1 / (s1 . e1) [s2 . e2, s1 . s, s2 . d], s1 = d x e2, s2 = s x e1.
bool moller_trumbore(vec3 o, vec3 d, int id, out float t, out float b1, out float b2) {
    vec3 p0 = tri_vertex(id, 0);
    vec3 e1 = tri_vertex(id, 1) - p0;
    vec3 e2 = tri_vertex(id, 2) - p0;
    vec3 s = o - p0;
    vec3 s1 = cross(d, e2);
    vec3 s2 = cross(s, e1);
    float det = dot(s1, e1);
    t = b1 = b2 = 0.0;
    if (abs(det) <= 1e-12 * length(d) * length(e1) * length(e2)) {
        return false;  // the ray is parallel to the triangle's plane
    }
    float inv = 1.0 / det;
    t = dot(s2, e2) * inv;
    b1 = dot(s1, s) * inv;
    b2 = dot(s2, d) * inv;
    return b1 >= 0.0 && b2 >= 0.0 && b1 + b2 <= 1.0;
}

// --- the watertight test -------------------------------------------------------------------------
// GLSL 3.30 has no double, so the paper's fallback (recompute an edge function that rounds to 0 in
// double, where a product of two floats is exact) is done with 32-bit integers.

// The exact sign of a b - c d where the two products round to the same float (a tie). With the
// 24-bit mantissas m (implicit bit included) and exponent fields e, a b - c d is
// ±(m_a m_b 2^k - m_c m_d) 2^(e_c + e_d - 300) with k = e_a + e_b - e_c - e_d in [-2, 2]: a tie
// leaves the two 48-bit products less than 2^26 apart, so uint arithmetic modulo 2^32 (which keeps
// their low 32 bits) gives the difference exactly. A zero or denormal factor, or a product near the
// ends of the float range, leaves the tie as it is (0: on the edge, counted inside).
int exact_difference_sign(float a, float b, float c, float d) {
    uvec4 bits = floatBitsToUint(vec4(a, b, c, d));
    uvec4 e = (bits >> 23) & 0xFFu;
    uvec4 m = (bits & 0x7FFFFFu) | 0x800000u;
    int k = int(e.x + e.y) - int(e.z + e.w);
    int ep = int(e.z + e.w) - 127;  // about the products' exponent field
    if (any(equal(e, uvec4(0u))) || k < -2 || k > 2 || ep < 4 || ep > 250) return 0;
    uint ab = m.x * m.y;  // the low 32 bits of the exact products of the mantissas
    uint cd = m.z * m.w;
    int diff = int(k >= 0 ? (ab << uint(k)) - cd : ab - (cd << uint(-k)));
    int sign = diff > 0 ? 1 : diff < 0 ? -1 : 0;
    return ((bits.x ^ bits.y) >> 31) == 0u ? sign : -sign;  // times the sign of a b (that of c d)
}

// The sign of an edge function x1 y2 - y1 x2 from its two rounded products p = x1 y2, q = y1 x2. They
// are compared rather than subtracted, so no fused multiply-add can round this triangle and its
// neighbour across the edge differently: the neighbour compares the same two numbers the other way
// round. Rounding is monotonic, so the comparison is right, or a tie (0) for exact_difference_sign.
int rounded_sign(float p, float q) {
    return p > q ? 1 : p < q ? -1 : 0;
}

// A vertex in the ray's sheared frame: (x, y) in the plane across the ray, z = distance along it.
vec3 sheared(Ray r, vec3 p) {
    return r.m * (p - r.o);
}

// Woop, Benthin, Wald (2013): edge functions U, V, W of the sheared triangle at the ray (the 2D
// origin); the ray hits unless some are < 0 and some > 0 (an exact 0 is on the edge and counts as
// inside: the conservative tie rule, so a ray exactly through a shared edge hits both triangles and
// never neither). t = (U A_z + V B_z + W C_z) / (U + V + W), b1 = V / det, b2 = W / det.
bool watertight(Ray r, int id, out float t, out float b1, out float b2) {
    vec3 a = sheared(r, tri_vertex(id, 0));
    vec3 b = sheared(r, tri_vertex(id, 1));
    vec3 c = sheared(r, tri_vertex(id, 2));
    t = b1 = b2 = 0.0;
    // U = C_x B_y - C_y B_x, V = A_x C_y - A_y C_x, W = B_x A_y - B_y A_x: signs from the rounded products,
    // ties settled exactly
    float pu = c.x * b.y, pv = a.x * c.y, pw = b.x * a.y;
    int su = rounded_sign(pu, c.y * b.x);
    int sv = rounded_sign(pv, a.y * c.x);
    int sw = rounded_sign(pw, b.y * a.x);
    su = su != 0 ? su : exact_difference_sign(c.x, b.y, c.y, b.x);
    sv = sv != 0 ? sv : exact_difference_sign(a.x, c.y, a.y, c.x);
    sw = sw != 0 ? sw : exact_difference_sign(b.x, a.y, b.y, a.x);
    if (min(su, min(sv, sw)) < 0 && max(su, max(sv, sw)) > 0) return false;
    float u = c.x * b.y - c.y * b.x;
    float v = a.x * c.y - a.y * c.x;
    float w = b.x * a.y - b.y * a.x;
    float det = u + v + w;
    if (det == 0.0) return false;  // the ray lies in the triangle's plane
    float inv = 1.0 / det;
    t = (u * a.z + v * b.z + w * c.z) * inv;
    b1 = v * inv;
    b2 = w * inv;
    return true;
}
