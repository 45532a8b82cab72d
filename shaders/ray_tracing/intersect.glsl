// Ray-triangle and ray-mesh intersection (lecture 5): the watertight test of Woop, Benthin and Wald
// (2013, the default) and the lecture's Möller-Trumbore, nearest hit by linear search, and the uniform
// grid walked with 3D-DDA. CPU twins: viewer/rays.py (watertight, moller_trumbore) and
// demos/ray_tracing/grid.py.

#include "triangle.glsl"
#include "common/dda.glsl"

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
// Woo: common/dda.glsl) and test only their triangles; stop once the best hit lies before the
// current cell's exit.
// Both walk the same loop with one call of test_triangle, so the compiler cannot round the same
// test differently in the two modes: the grid changes which triangles are tested, not the answer.
Hit nearest_hit(vec3 o, vec3 d, float t_min, float t_max, inout int tests) {
    Hit h = Hit(t_max, -1, 0.0, 0.0);
    Ray ray = make_ray(o, d);
    bool grid = u_use_grid == 1;
    Walk w;    // the walk and the end of the ray's range in the grid: read only when grid
    float t1;
    if (grid && !walk_enter(o, d, u_grid_lo, u_cell_size, u_grid_res, t_min, t_max, w, t1)) return h;
    int max_steps = grid ? u_grid_res.x + u_grid_res.y + u_grid_res.z + 3 : 1;
    for (int k = 0; k < max_steps; ++k) {
        int first = 0;
        int count = u_triangle_count;
        if (grid) {
            vec2 fc = texelFetch(u_cells, table_at(w.cell.x + u_grid_res.x * (w.cell.y + u_grid_res.y * w.cell.z)), 0).xy;
            first = int(fc.x);
            count = int(fc.y);
        }
        for (int j = 0; j < count; ++j) {
            int id = grid ? int(texelFetch(u_cell_items, table_at(first + j), 0).x) : j;
            test_triangle(ray, id, t_min, h, tests);
        }
        if (!grid) break;
        float t_exit = walk_exit(w);
        if (h.t <= t_exit || t_exit >= t1) break;
        if (!walk_next(w, u_grid_res)) break;
    }
    return h;
}
