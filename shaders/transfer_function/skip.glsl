// Empty-space skipping: the macro cells of B^3 voxels (B = u_macro_cell) a ray crosses, walked in
// order by 3D-DDA (Amanatides & Woo) as ray_tracing walks its uniform grid. A cell is empty when the
// transfer function's opacity is 0 over the cell's [min, max] (padded by one voxel): every sample in
// it is transparent. CPU twin: demos/transfer_function/skipping.py (macro_walk).

uniform sampler3D u_macro;   // R32F per macro cell: 1 = empty (skipped), 0 = to be sampled
uniform ivec3 u_macro_res;   // cells along x, y, z: ceil(n / B)
uniform vec3 u_macro_size;   // one cell in world units: B voxels

const float WALK_BIG = 1e30;

struct Walk {
    ivec3 cell;   // the cell the ray is in
    ivec3 stp;    // step_a = sign(d_a) (0 along an axis the ray does not move on)
    vec3 tmax;    // t where the ray crosses the cell's next face along each axis
    vec3 tdelta;  // dt_a = s_a / |d_a|: t between two faces along axis a
};

// Start in the cell of o + t_entry d (clamped into the grid, as the entry point lies on its box).
Walk walk_start(vec3 o, vec3 d, vec3 lo, float t_entry) {
    Walk w;
    vec3 p = o + t_entry * d;
    w.cell = clamp(ivec3(floor((p - lo) / u_macro_size)), ivec3(0), u_macro_res - 1);
    w.stp = ivec3(0);
    w.tmax = vec3(WALK_BIG);
    w.tdelta = vec3(WALK_BIG);
    for (int a = 0; a < 3; ++a) {
        if (abs(d[a]) >= 1e-12) {
            w.stp[a] = d[a] > 0.0 ? 1 : -1;
            float boundary = lo[a] + float(w.cell[a] + (w.stp[a] > 0 ? 1 : 0)) * u_macro_size[a];
            w.tmax[a] = (boundary - o[a]) / d[a];
            w.tdelta[a] = u_macro_size[a] / abs(d[a]);
        }
    }
    return w;
}

// t_out = min_a t_max,a: where the ray leaves the current cell.
float walk_exit(Walk w) {
    return min(w.tmax.x, min(w.tmax.y, w.tmax.z));
}

bool walk_empty(Walk w) {
    return texelFetch(u_macro, w.cell, 0).r > 0.5;
}

// Step to the neighbour across the nearest face (ties: x, y, z); false once the ray leaves the grid.
bool walk_next(inout Walk w) {
    int axis = (w.tmax.x <= w.tmax.y && w.tmax.x <= w.tmax.z) ? 0 : (w.tmax.y <= w.tmax.z ? 1 : 2);
    w.cell[axis] += w.stp[axis];
    w.tmax[axis] += w.tdelta[axis];
    return w.cell[axis] >= 0 && w.cell[axis] < u_macro_res[axis];
}
