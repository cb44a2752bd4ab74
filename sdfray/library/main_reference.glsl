// Monte Carlo reference entry point (sdfray/render/montecarlo.py): one invocation per pixel
// adds one batch of samples to a float accumulator, so a long reference is many short
// dispatches (progress between them, no driver watchdog). NOT PORTABLE to GLSL ES 3.00
// (compute shaders and images need ES 3.10).
layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba32f, binding = 0) uniform highp image2D u_accum;
uniform ivec2 u_tileOffset;     // tile origin in the image, row 0 = top
uniform ivec2 u_tileSize;       // its size (the image can be larger: render/montecarlo.py)
uniform int u_refFirst;         // this batch: samples u_refFirst .. u_refFirst + u_refCount - 1
uniform int u_refCount;
uniform int u_refLayers;        // REF_SHADOW | REF_AO

void main() {
    ivec2 local = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = u_tileSize;
    if (local.x >= size.x || local.y >= size.y) return;
    ivec2 pixel = u_tileOffset + local;
    // row 0 of the image is the top row; fragCoord counts from the bottom as gl_FragCoord does
    vec2 fragCoord = vec2(float(pixel.x) + 0.5, u_resolution.y - float(pixel.y) - 0.5);
    vec3 sums = referencePixel(fragCoord, u_refFirst, u_refCount, u_refLayers);
    vec4 before = u_refFirst == 0 ? vec4(0.0) : imageLoad(u_accum, local);
    imageStore(u_accum, local, before + vec4(sums, 0.0));
}
