// sdfray GLSL shading library -- instanced shapes
//
// The copies of an instances node are data: two RGBA float textures per set (layout in
// sdfray/bvh.py), read with texelFetch, so the shader is the same for ten copies or a million.
//   data  texel 2i = (position, scale), texel 2i+1 = (rotation quaternion xyz, material id)
//         for slot i in leaf order; scale 0 marks an empty slot; material -1 = the shape's own
//   nodes texel 2n = box min, texel 2n+1 = box max of BVH node n (heap order: children 2n+1,
//         2n+2; leaves from 2^levels - 1)
// codegen writes sceneInstances<j>(p) for each set: a depth-first search of its BVH with these
// helpers, nearer child first, skipping nodes farther than the best distance so far.
// NumPy twins: instances.py beside this file.

// The texel of entry i of a texture filled row by row, 2^INST_TEXTURE_SHIFT texels a row.
ivec2 texelOf(int i) {
    return ivec2(i & ((1 << INST_TEXTURE_SHIFT) - 1), i >> INST_TEXTURE_SHIFT);
}

vec4 fetchTexel(sampler2D t, int i) {
    return texelFetch(t, texelOf(i), 0);
}

// Distance from p to an axis-aligned box (0 inside). Exact.
float boxDistance(vec3 p, vec3 lo, vec3 hi) {
    return length(max(max(lo - p, p - hi), 0.0));
}

float nodeDistance(sampler2D nodes, int n, vec3 p) {
    return boxDistance(p, fetchTexel(nodes, 2 * n).xyz, fetchTexel(nodes, 2 * n + 1).xyz);
}

// v turned by the unit quaternion q = (x, y, z, w).
vec3 quatRotate(vec4 q, vec3 v) {
    vec3 t = 2.0 * cross(q.xyz, v);
    return v + q.w * t + cross(q.xyz, t);
}

// p in the frame of the instance stored as the texels a = (position, scale) and
// b = (rotation xyz, material); w >= 0 was chosen when the data was made, so it is rebuilt.
vec3 instanceLocal(vec4 a, vec4 b, vec3 p) {
    float w = sqrt(max(1.0 - dot(b.xyz, b.xyz), 0.0));
    return quatRotate(vec4(-b.xyz, w), p - a.xyz) / a.w;
}
