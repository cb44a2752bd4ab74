// Brick-sampling entry point: sceneSDF(p).x at every corner of a list of bricks of a regular
// grid (mesh export, sdfray/mesh/sample.py). The GPU makes the points itself, so only the
// brick list goes up and one float per sample comes back. Work group y = the brick; each
// invocation x = one line (i, j) of the brick, its samples k = 0 .. S-1 in a loop (one
// distance per invocation left llvmpipe's per-invocation cost dominant). Sample (i, j, k) of
// brick b lands at ((b * S + i) * S + j) * S + k, S = u_brickSide, so the host reads the
// result as an array (bricks, S, S, S) indexed [b, x, y, z].
// NOT PORTABLE to GLSL ES 3.00 (compute shaders and storage buffers need ES 3.10).
layout(local_size_x = 32) in;
layout(std430, binding = 0) readonly buffer Bricks { ivec4 bricks[]; };  // xyz = first corner
layout(std430, binding = 1) writeonly buffer Samples { float samples[]; };
uniform vec3 u_gridOrigin;   // world position of grid corner (0, 0, 0)
uniform float u_voxel;       // grid spacing
uniform int u_brickSide;     // samples along each edge of a brick (cells + 1)

void main() {
    int line = int(gl_GlobalInvocationID.x);
    if (line >= u_brickSide * u_brickSide) return;
    int b = int(gl_WorkGroupID.y);
    ivec3 first = bricks[b].xyz + ivec3(line / u_brickSide, line % u_brickSide, 0);
    int out0 = (b * u_brickSide * u_brickSide + line) * u_brickSide;
    for (int k = 0; k < u_brickSide; k++) {
        vec3 p = u_gridOrigin + u_voxel * vec3(first + ivec3(0, 0, k));
        samples[out0 + k] = sceneSDF(p).x;
    }
}
