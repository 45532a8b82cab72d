// 3D-DDA (Amanatides & Woo 1987): the cells of a uniform grid that a ray o + t d crosses, in order
// (lecture 5, "walk the ray through the volume in order"). One walk for the ray-tracing demo's grid
// (ray_tracing/intersect.glsl), the acceleration demo's grids (acceleration/traverse.glsl) and the
// macro cells of empty-space skipping (transfer_function/skip.glsl); each caller decides what to do in
// a cell and when to stop (transfer_function clips the volume's box itself, volume.glsl: ray_box, and
// calls walk_start, walk_exit and walk_next only). The grid comes as arguments: its lowest corner lo, the cell size s and res
// cells per axis (cell c spans [lo + c s, lo + (c + 1) s]); nothing here reads a demo's uniform.
//   clip  (box_range): the slab test against the grid's box [lo, lo + res s] gives [t0, t1]
//         (walk_enter: the clip, then the start at t0);
//   start (walk_start): the cell of p = o + t_entry d, c = clamp(floor((p - lo) / s), 0, res - 1) (the
//         entry point lies on the box, so rounding may put it one cell outside); per axis a with
//         |d_a| >= WALK_PARALLEL: step_a = sign(d_a),
//           t_max,a   = (lo_a + (c_a + [step_a > 0]) s_a - o_a) / d_a   where the ray crosses the next face,
//           t_delta,a = s_a / |d_a|                                    t between two faces along a;
//         an axis the ray does not move on: step_a = 0, t_max,a = t_delta,a = WALK_BIG (never the nearest);
//   exit  (walk_exit): t_out = min_a t_max,a, where the ray leaves the current cell;
//   next  (walk_next): cross the nearest face (ties: x, then y, then z): c_a += step_a,
//         t_max,a += t_delta,a; false once c_a leaves [0, res_a) (the ray has left the grid).
// CPU twins, line by line: demos/ray_tracing/grid.py (grid_nearest_hit), demos/acceleration/traverse.py
// (walk_grid; the slab test is demos/acceleration/primitives.py: box_test) and
// demos/transfer_function/skipping.py (macro_walk).

const float WALK_BIG = 1e30;        // "infinity" of the walk (grid.py, primitives.py, skipping.py: BIG)
const float WALK_PARALLEL = 1e-12;  // |d_a| below this: parallel to axis a (primitives.py: PARALLEL; grid.py and
                                    // skipping.py: 1e-12)

struct Walk {
    ivec3 cell;   // the cell the ray is in
    ivec3 stp;    // step_a = sign(d_a) (0 along an axis the ray does not move on)
    vec3 tmax;    // t where the ray crosses the cell's next face along each axis
    vec3 tdelta;  // dt_a = s_a / |d_a|: t between two faces along axis a
};

// Slab test: t0 = max(t_lo, entries), t1 = min(t_hi, exits); the ray meets the box when t0 <= t1
// (less or equal: a flat box, a planar axis-aligned leaf such as the ground, is still hit).
bool box_range(vec3 o, vec3 d, vec3 lo, vec3 hi, float t_lo, float t_hi, out float t0, out float t1) {
    t0 = t_lo;
    t1 = t_hi;
    for (int i = 0; i < 3; ++i) {  // slab i
        if (abs(d[i]) < WALK_PARALLEL) {
            if (o[i] < lo[i] || o[i] > hi[i]) return false;
        } else {
            float ta = (lo[i] - o[i]) / d[i];
            float tb = (hi[i] - o[i]) / d[i];
            t0 = max(t0, min(ta, tb));
            t1 = min(t1, max(ta, tb));
        }
    }
    return t0 <= t1;
}

// Start in the cell of o + t_entry d (clamped into the grid, as the entry point lies on its box).
Walk walk_start(vec3 o, vec3 d, vec3 lo, vec3 size, ivec3 res, float t_entry) {
    Walk w;
    vec3 p = o + t_entry * d;
    w.cell = clamp(ivec3(floor((p - lo) / size)), ivec3(0), res - 1);
    w.stp = ivec3(0);
    w.tmax = vec3(WALK_BIG);
    w.tdelta = vec3(WALK_BIG);
    for (int a = 0; a < 3; ++a) {
        if (abs(d[a]) >= WALK_PARALLEL) {
            w.stp[a] = d[a] > 0.0 ? 1 : -1;
            float boundary = lo[a] + float(w.cell[a] + (w.stp[a] > 0 ? 1 : 0)) * size[a];
            w.tmax[a] = (boundary - o[a]) / d[a];
            w.tdelta[a] = size[a] / abs(d[a]);
        }
    }
    return w;
}

// Enter the grid along o + t d, t in [t_lo, t_hi]: clip to its box [lo, lo + res s] (false: the ray
// misses it), start in the entry cell; t_end: where the ray's range ends, min(t_hi, the box's exit).
bool walk_enter(vec3 o, vec3 d, vec3 lo, vec3 size, ivec3 res, float t_lo, float t_hi, out Walk w, out float t_end) {
    float t_entry;
    if (!box_range(o, d, lo, lo + vec3(res) * size, t_lo, t_hi, t_entry, t_end)) return false;
    w = walk_start(o, d, lo, size, res, t_entry);
    return true;
}

// t_out = min_a t_max,a: where the ray leaves the current cell.
float walk_exit(Walk w) {
    return min(w.tmax.x, min(w.tmax.y, w.tmax.z));
}

// Step to the neighbour across the nearest face (ties: x, y, z); false once the ray leaves the grid.
bool walk_next(inout Walk w, ivec3 res) {
    int axis = (w.tmax.x <= w.tmax.y && w.tmax.x <= w.tmax.z) ? 0 : (w.tmax.y <= w.tmax.z ? 1 : 2);
    w.cell[axis] += w.stp[axis];
    w.tmax[axis] += w.tdelta[axis];
    return w.cell[axis] >= 0 && w.cell[axis] < res[axis];
}
