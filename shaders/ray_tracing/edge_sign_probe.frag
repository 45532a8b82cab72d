#version 330 core
// The probe of the check exact_tie_signs (demos/ray_tracing/ties.py): for one input (a, b, c, d) per
// pixel, the sign of the edge function a b - c d as triangle.glsl's watertight test takes it: the two
// rounded products compared (rounded_sign), a tie settled in exact integer arithmetic
// (exact_difference_sign). Out: (that sign, the rounded comparison alone).
#include "intersect.glsl"

uniform sampler2D u_in;
out vec4 f_color;

void main() {
    vec4 q = texelFetch(u_in, ivec2(gl_FragCoord.xy), 0);
    int s = rounded_sign(q.x * q.y, q.z * q.w);
    int e = s != 0 ? s : exact_difference_sign(q.x, q.y, q.z, q.w);
    f_color = vec4(float(e), float(s), 0.0, 1.0);
}
