// Point-query entry point: sceneSDF(p) for a buffer of points, one invocation per point
// (Scene.distance on the GPU, and the oracle tests' distance comparison). NOT PORTABLE to
// GLSL ES 3.00 (compute shaders and storage buffers need ES 3.10).
layout(local_size_x = 64) in;
layout(std430, binding = 0) readonly buffer Points { vec4 points[]; };   // xyz = p (w unused)
layout(std430, binding = 1) writeonly buffer Results { vec2 results[]; }; // sceneSDF(p)
uniform int u_pointCount;

void main() {
    int i = int(gl_GlobalInvocationID.x);
    if (i >= u_pointCount) return;
    results[i] = sceneSDF(points[i].xyz);
}
