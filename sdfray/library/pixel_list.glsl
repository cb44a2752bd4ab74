// A list of pixels of a tile, for the compute passes that shade only some of them (the split
// samples and the outlier pass, main_compute.glsl): the dispatch that shades them one
// invocation each (glDispatchComputeIndirect; the host sets it to 0, 1, 1 and the count to 0
// first), how many, and the pixels. NOT PORTABLE to GLSL ES 3.00 (no storage buffers).
layout(std430, binding = 4) buffer PixelList {
    uvec3 u_listGroups;
    uint u_listed;
    ivec2 u_list[];
};

void listPixel(ivec2 local) {
    uint i = atomicAdd(u_listed, 1u);
    u_list[i] = local;
    atomicMax(u_listGroups.x, i / 64u + 1u);
}
