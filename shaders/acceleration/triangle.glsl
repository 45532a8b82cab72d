// The ray-triangle test every structure calls: the watertight test of Woop, Benthin and Wald (2013),
// the very GLSL the ray-tracing demo uses (shaders/ray_tracing/triangle.glsl: make_ray, watertight,
// tri_vertex and u_triangles — here p0, p1, p2 (w = 1) per row). A ray through an edge two triangles
// share hits one of them or both, never neither. CPU twin: demos/acceleration/primitives.py,
// TRIANGLE_TEST (viewer/rays.py: watertight).
#include "ray_tracing/triangle.glsl"

bool triangle_hit(Ray r, int id, out float t) {
    float b1, b2;
    return watertight(r, id, t, b1, b2);
}
