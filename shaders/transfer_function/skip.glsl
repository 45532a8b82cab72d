// Empty-space skipping: the macro cells of B^3 voxels (B = u_macro_cell) a ray crosses, walked in
// order by the 3D-DDA (Amanatides & Woo) that walks ray_tracing's uniform grid (common/dda.glsl: Walk,
// walk_exit; here over the macro grid). A cell is empty when the transfer function's opacity is 0 over
// the cell's [min, max] (padded by one voxel): every sample in it is transparent. CPU twin:
// demos/transfer_function/skipping.py (macro_walk).
#include "common/dda.glsl"

uniform sampler3D u_macro;   // R32F per macro cell: 1 = empty (skipped), 0 = to be sampled
uniform ivec3 u_macro_res;   // cells along x, y, z: ceil(n / B)
uniform vec3 u_macro_size;   // one cell in world units: B voxels

// Start in the macro cell of o + t_entry d (the grid's lowest corner lo is the volume box's).
Walk walk_start(vec3 o, vec3 d, vec3 lo, float t_entry) {
    return walk_start(o, d, lo, u_macro_size, u_macro_res, t_entry);
}

bool walk_empty(Walk w) {
    return texelFetch(u_macro, w.cell, 0).r > 0.5;
}

// Step to the neighbouring macro cell; false once the ray leaves the grid.
bool walk_next(inout Walk w) {
    return walk_next(w, u_macro_res);
}
