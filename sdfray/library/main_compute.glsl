// Headless entry point: one invocation per pixel of a tile. NOT PORTABLE to GLSL ES 3.00
// (compute shaders and images need ES 3.10); the browser uses main_fragment.glsl.
layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba8, binding = 0) writeonly uniform highp image2D u_output;
uniform ivec2 u_tileOffset;     // tile origin in the image, row 0 = top

void main() {
    ivec2 local = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(u_output);
    if (local.x >= size.x || local.y >= size.y) return;
    ivec2 pixel = u_tileOffset + local;
    // row 0 of the image is the top row; fragCoord counts from the bottom as gl_FragCoord does
    vec2 fragCoord = vec2(float(pixel.x) + 0.5, u_resolution.y - float(pixel.y) - 0.5);
    imageStore(u_output, local, vec4(renderAA(fragCoord), 1.0));
}
