// Pass 0 of a round of the outlier pass (outliers.glsl) as a program of its own: it lists the
// pixels of the outliers' neighbourhoods in the picture u_sum for main_compute.glsl to shade,
// and copies every other pixel to u_next. It runs no scene code: as a pass of the scene's
// program over the tile it cost llvmpipe about a frame of one sample.
layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba32f, binding = 2) uniform highp image2D u_sum;   // the picture so far
layout(rgba32f, binding = 3) uniform highp image2D u_next;  // the round's picture
uniform ivec2 u_tileSize;       // the tile's size (the images can be larger)

void main() {
    ivec2 local = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = u_tileSize;
    if (local.x >= size.x || local.y >= size.y) return;
    vec3 block[25];
    for (int k = 0; k < 25; k++) {
        ivec2 q = clamp(local + ivec2(k % 5 - 2, k / 5 - 2), ivec2(0), size - 1);
        block[k] = imageLoad(u_sum, q).rgb;
    }
    vec4 own = imageLoad(u_sum, local);   // a = 2: an earlier round shaded it
    if (own.a < 1.5 && aaNearOutlier(block, local, size)) listPixel(local);
    else imageStore(u_next, local, own);   // it keeps its colour
}
