// Walking a ray through an acceleration structure (lecture 5), per pixel in float32. CPU twin:
// demos/acceleration/traverse.py (same order of tests, same counters, same tie rule).
//   u_mode 0: a tree of boxes from node 0 (BVH median/SAH, k-d tree, octree; brute force = one leaf)
//   u_mode 1: a uniform grid walked by 3D-DDA, each cell a list of triangles
//   u_mode 2: a grid of trees: the DDA, and in each cell the walk of that cell's tree
// Counters: nodes = nodes taken off the stack and box-tested + cells entered; tests = triangle tests
// (repeats included).
#include "triangle.glsl"
#include "common/dda.glsl"

uniform sampler2D u_nodes;   // RGBA32F, two texels per node: (lo, first), (hi, code); TABLE_WIDTH nodes a row
uniform sampler2D u_items;   // R32F: triangle ids of the leaves / cells, TABLE_WIDTH a row
uniform sampler2D u_cells;   // RG32F: grid (first, count) into u_items; hybrid (root node or -1, 0)
uniform int u_mode;
uniform ivec3 u_grid_res;
uniform vec3 u_grid_lo;
uniform vec3 u_cell_size;

const int TABLE_WIDTH = 1024;  // traverse.py / demo.py: TABLE_WIDTH
const int STACK = 64;          // traverse.py: STACK
const int ALL_AXES = 3;        // trees.py: ALL_AXES (2^3 children, bit j = upper half on axis j)
const float BIG = 1e30;        // primitives.py: BIG
const float BOX_TOL = 1e-4;    // traverse.py: BOX_TOL

struct Hit {
    float t;     // the best hit so far (the ray's t_max while nothing is hit)
    int id;      // its triangle, -1 for none
    int nodes;   // nodes and cells visited
    int tests;   // triangle tests
};

ivec2 table_at(int k) {
    return ivec2(k % TABLE_WIDTH, k / TABLE_WIDTH);
}

vec4 node_texel(int node, int k) {
    return texelFetch(u_nodes, ivec2(2 * (node % TABLE_WIDTH) + k, node / TABLE_WIDTH), 0);
}

int item(int k) {
    return int(texelFetch(u_items, table_at(k), 0).x);
}

// nearest first; on a tie the lower index, whatever the order of the tests
void test_triangle(Ray r, int id, float t_lo, inout Hit h) {
    h.tests += 1;
    float t;
    if (triangle_hit(r, id, t) && t > t_lo && (t < h.t || (t == h.t && id < h.id))) {
        h.t = t;
        h.id = id;
    }
}

// Pop a node, test its box against [t_lo, t_best (1 + BOX_TOL)] (box_range, the slab test of
// common/dda.glsl that also clips the grids' rays); a leaf tests its triangles, an
// interior node pushes its children far to near so that the near child is popped first. Empty
// leaves are never pushed.
#define PUSH(child) { int c_ = (child); if (int(node_texel(c_, 1).w) != -1 && sp < STACK) { stack[sp] = c_; sp += 1; } }

void walk_tree(Ray r, int root, float t_lo, inout Hit h) {
    vec3 o = r.o;
    vec3 d = r.d;
    int stack[STACK];
    int sp = 0;
    if (root >= 0) {
        stack[0] = root;
        sp = 1;
    }
    for (int guard = 0; guard < 100000 && sp > 0; ++guard) {
        sp -= 1;
        int node = stack[sp];
        h.nodes += 1;
        vec4 a = node_texel(node, 0);
        vec4 b = node_texel(node, 1);
        float t0, t1;
        if (!box_range(o, d, a.xyz, b.xyz, t_lo, h.t + BOX_TOL * abs(h.t), t0, t1)) continue;
        int first = int(a.w);
        int code = int(b.w);
        if (code < 0) {
            for (int j = 0; j < -code - 1; ++j) {
                test_triangle(r, item(first + j), t_lo, h);
            }
        } else if (code < ALL_AXES) {
            int near = d[code] < 0.0 ? 1 : 0;  // two children split on axis `code`, lower one first
            PUSH(first + 1 - near);
            PUSH(first + near);
        } else {
            int m = (d.x < 0.0 ? 1 : 0) | (d.y < 0.0 ? 2 : 0) | (d.z < 0.0 ? 4 : 0);
            for (int i = 7; i >= 0; --i) {
                PUSH(first + (i ^ m));
            }
        }
    }
}

// The nearest hit with t_lo < t < t_hi and the ray's counters. u_mode 0: the tree from node 0.
// Grids: clip to the grid's box, then the 3D-DDA (Amanatides & Woo, common/dda.glsl) through the
// cells; in each cell its triangles (u_mode 1) or its
// tree (u_mode 2); stop once the best hit lies before the cell's exit. (One call of walk_tree, so
// the compiler inlines it once.)
Hit nearest_hit(vec3 o, vec3 d, float t_lo, float t_hi) {
    Hit h = Hit(t_hi, -1, 0, 0);
    Ray ray = make_ray(o, d);  // the watertight test's permutation and shear, once per ray
    bool grid = u_mode != 0;
    Walk w;    // the walk and the end of the ray's range in the grid: read only when grid
    float t1;
    if (grid && !walk_enter(o, d, u_grid_lo, u_cell_size, u_grid_res, t_lo, t_hi, w, t1)) return h;
    int steps = grid ? u_grid_res.x + u_grid_res.y + u_grid_res.z + 3 : 1;
    for (int k = 0; k < steps; ++k) {
        int root = 0;
        int first = 0;
        int count = 0;
        if (grid) {
            vec2 fc = texelFetch(u_cells, table_at(w.cell.x + u_grid_res.x * (w.cell.y + u_grid_res.y * w.cell.z)), 0).xy;
            h.nodes += 1;
            root = u_mode == 2 ? int(fc.x) : -1;
            first = int(fc.x);
            count = u_mode == 1 ? int(fc.y) : 0;
        }
        for (int j = 0; j < count; ++j) {
            test_triangle(ray, item(first + j), t_lo, h);
        }
        walk_tree(ray, root, t_lo, h);
        if (!grid) break;
        float t_exit = walk_exit(w);
        if (h.t <= t_exit || t_exit >= t1) break;
        if (!walk_next(w, u_grid_res)) break;
    }
    return h;
}
