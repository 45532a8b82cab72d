// Ray-triangle and ray-mesh intersection (lecture 5): the watertight test of Woop, Benthin and Wald
// (2013, the default) and the lecture's Möller-Trumbore, nearest hit by linear search, and the uniform
// grid walked with 3D-DDA. CPU twins: viewer/rays.py (watertight, moller_trumbore) and
// demos/ray_tracing/grid.py.

#include "triangle.glsl"

// u_triangles: one row per triangle, p0, p1, p2 (w = 1), (r, g, b, mirror)
uniform int u_triangle_count;
uniform int u_use_grid;
uniform sampler2D u_cells;       // RG32F: (first, count) of cell c into u_cell_items, c = x + rx (y + ry z)
uniform sampler2D u_cell_items;  // R32F: triangle ids, cell after cell
uniform ivec3 u_grid_res;        // cells per axis
uniform vec3 u_grid_lo;          // the grid's lowest corner
uniform vec3 u_cell_size;        // one voxel

// The ray-triangle test: 1 watertight (the default), 0 Möller-Trumbore. A compile-time switch (the demo
// builds one program per test): llvmpipe runs both sides of an `if`, so a uniform would cost both tests.
#ifndef WATERTIGHT
#define WATERTIGHT 1
#endif

const int TABLE_WIDTH = 1024;    // texels per row of u_cells and u_cell_items (grid.py: TABLE_WIDTH)
const float BIG = 1e30;          // "infinity" of the traversal (grid.py: BIG)

struct Hit {
    float t;   // distance along the ray (unit d); the ray's t_max when nothing was hit
    int id;    // triangle index, -1 for none
    float b1;
    float b2;
};

vec4 tri_material(int id) {
    return texelFetch(u_triangles, ivec2(3, id), 0);
}

void test_triangle(Ray r, int id, float t_min, inout Hit h, inout int tests) {
    tests += 1;
    float t, b1, b2;
#if WATERTIGHT
    bool inside = watertight(r, id, t, b1, b2);
#else
    bool inside = moller_trumbore(r.o, r.d, id, t, b1, b2);
#endif
    // nearest first; on a tie the lower index, whatever the order of the tests (grid cells)
    if (inside && t > t_min && (t < h.t || (t == h.t && id < h.id))) {
        h = Hit(t, id, b1, b2);
    }
}

ivec2 table_at(int k) {
    return ivec2(k % TABLE_WIDTH, k / TABLE_WIDTH);
}

// The nearest hit. Linear search (u_use_grid == 0): every triangle, in index order. Uniform grid:
// clip the ray to the grid's box, then visit the cells it crosses in order (3D-DDA, Amanatides &
// Woo) and test only their triangles; stop once the best hit lies before the current cell's exit.
// Both walk the same loop with one call of test_triangle, so the compiler cannot round the same
// test differently in the two modes: the grid changes which triangles are tested, not the answer.
Hit nearest_hit(vec3 o, vec3 d, float t_min, float t_max, inout int tests) {
    Hit h = Hit(t_max, -1, 0.0, 0.0);
    Ray ray = make_ray(o, d);
    bool grid = u_use_grid == 1;
    vec3 lo = u_grid_lo;
    vec3 hi = u_grid_lo + vec3(u_grid_res) * u_cell_size;
    float t0 = t_min;
    float t1 = t_max;
    ivec3 cell = ivec3(0);
    ivec3 stp = ivec3(0);
    vec3 tmax = vec3(BIG);
    vec3 tdelta = vec3(BIG);
    if (grid) {
        for (int a = 0; a < 3; ++a) {
            if (abs(d[a]) < 1e-12) {
                if (o[a] < lo[a] || o[a] > hi[a]) return h;
            } else {
                float ta = (lo[a] - o[a]) / d[a];
                float tb = (hi[a] - o[a]) / d[a];
                t0 = max(t0, min(ta, tb));
                t1 = min(t1, max(ta, tb));
            }
        }
        if (t0 > t1) return h;
        vec3 p = o + t0 * d;
        cell = clamp(ivec3(floor((p - lo) / u_cell_size)), ivec3(0), u_grid_res - 1);
        for (int a = 0; a < 3; ++a) {
            if (abs(d[a]) >= 1e-12) {
                stp[a] = d[a] > 0.0 ? 1 : -1;
                float boundary = lo[a] + float(cell[a] + (stp[a] > 0 ? 1 : 0)) * u_cell_size[a];
                tmax[a] = (boundary - o[a]) / d[a];
                tdelta[a] = u_cell_size[a] / abs(d[a]);
            }
        }
    }
    int max_steps = grid ? u_grid_res.x + u_grid_res.y + u_grid_res.z + 3 : 1;
    for (int k = 0; k < max_steps; ++k) {
        int first = 0;
        int count = u_triangle_count;
        if (grid) {
            vec2 fc = texelFetch(u_cells, table_at(cell.x + u_grid_res.x * (cell.y + u_grid_res.y * cell.z)), 0).xy;
            first = int(fc.x);
            count = int(fc.y);
        }
        for (int j = 0; j < count; ++j) {
            int id = grid ? int(texelFetch(u_cell_items, table_at(first + j), 0).x) : j;
            test_triangle(ray, id, t_min, h, tests);
        }
        if (!grid) break;
        float t_exit = min(tmax.x, min(tmax.y, tmax.z));
        if (h.t <= t_exit || t_exit >= t1) break;
        int axis = (tmax.x <= tmax.y && tmax.x <= tmax.z) ? 0 : (tmax.y <= tmax.z ? 1 : 2);
        cell[axis] += stp[axis];
        if (cell[axis] < 0 || cell[axis] >= u_grid_res[axis]) break;
        tmax[axis] += tdelta[axis];
    }
    return h;
}
