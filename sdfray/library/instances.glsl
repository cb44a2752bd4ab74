// sdfray GLSL shading library -- instanced shapes
//
// The copies of an instances node are data: three textures per set (layout and the argument
// for exactness in sdfray/grid.py), read with texelFetch, so the shader is the same for ten
// copies or a million.
//   data   RGBA32F: texel 2i = (position, scale), texel 2i+1 = (rotation quaternion xyz,
//          material id) of slot i; material -1 = the shape's own
//   cells  RGBA32I: cell x + nx * (y + ny * z) of a uniform grid = (start, count,
//          floatBitsToInt(bound), 0): its candidates are list[start .. start + count - 1], and
//          every copy not listed is at least `bound` from every point of the cell
//   list   R32I: the candidates' slots, one cell after another, each cell's sorted by the
//          distance from its centre to the copy's ball
// codegen writes sceneInstances<j>(p) for each set: the cell of p, then the nearest of its
// candidates, starting from the cell's bound.
// NumPy twins: instances.py beside this file.

// GLSL ES has no default precision for integer samplers, and float samplers default to lowp
// in fragment shaders (GLSL 4.30 accepts and ignores this)
precision highp isampler2D;
precision highp sampler2D;

// The texel of entry i of a texture filled row by row, 2^INST_TEXTURE_SHIFT texels a row.
ivec2 texelOf(int i) {
    return ivec2(i & ((1 << INST_TEXTURE_SHIFT) - 1), i >> INST_TEXTURE_SHIFT);
}

vec4 fetchTexel(sampler2D t, int i) {
    return texelFetch(t, texelOf(i), 0);
}

ivec4 fetchCell(isampler2D t, int i) {
    return texelFetch(t, texelOf(i), 0);
}

int fetchCandidate(isampler2D t, int i) {
    return texelFetch(t, texelOf(i), 0).x;
}

// The cell of a grid with corner lo, cells of edge h and dims cells that holds p (p is in the
// grid's box; the clamp only guards rounding at its faces).
ivec3 gridCoord(vec3 p, vec3 lo, float h, ivec3 dims) {
    return clamp(ivec3(floor((p - lo) / h)), ivec3(0), dims - 1);
}

// Distance from p to an axis-aligned box (0 inside). Exact.
float boxDistance(vec3 p, vec3 lo, vec3 hi) {
    return length(max(max(lo - p, p - hi), 0.0));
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

// Smooth instance sets: the BLEND_MAX nearest distances so far, ascending (empty: 1e30). d
// takes the last place if it is nearer than that one, then sinks to its rank (a fixed loop).
void blendInsert(inout float w[INST_BLEND_MAX], float d) {
    if (d >= w[INST_BLEND_MAX - 1]) return;
    w[INST_BLEND_MAX - 1] = d;
    for (int i = INST_BLEND_MAX - 1; i > 0; i--) {
        if (w[i] < w[i - 1]) {
            float t = w[i];
            w[i] = w[i - 1];
            w[i - 1] = t;
        }
    }
}

// The smooth union of the kept distances, folded nearest first: canonical (it does not depend
// on the copies' order), and one more than k beyond the fold so far changes nothing.
float blendFold(float w[INST_BLEND_MAX], float k) {
    float res = w[0];
    for (int i = 1; i < INST_BLEND_MAX; i++) {
        if (w[i] < 1e29) res = opSmoothUnion(vec2(res, 0.0), vec2(w[i], 0.0), k).x;
    }
    return res;
}
