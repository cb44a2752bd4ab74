// Headless entry point: one invocation per pixel of a tile. NOT PORTABLE to GLSL ES 3.00
// (compute shaders and images need ES 3.10); the browser uses main_fragment.glsl.
//
// u_aaPass < 0: a pixel's whole colour in one dispatch. Else its samples one dispatch each:
// pass 0 plans the pixel (coneT, refine) into u_plan, pass p shades sample p - 1 into the
// running sum in u_sum, and pass n * n stores the mean (in u_output unless the output is float,
// and in u_sum). The arithmetic and its order are renderAA's, so the picture is the same bytes.
// Why: llvmpipe ends every loop of a shader invocation (8 lanes) once all its loops together
// have run 65535 iterations (Mesa's LP_MAX_TGSI_LOOP_ITERATIONS, shared by every loop), which
// 16 samples of a large scene exceed: whole blocks of pixels came out with their shadow
// searches cut short.
//
// u_aaStage 1 is a round of the outlier pass (antialias.glsl) over the picture in u_sum (rgb,
// and a = 2 where an earlier round shaded it). Pass 0, over the tile, lists the pixels of the
// outliers' neighbourhoods in OutlierList (and sizes the dispatch that follows) and copies
// every other pixel to u_next; then the listed pixels alone, one invocation each, shade their
// samples into u_next (u_aaPass -1: all of them; p: sample p - 1, as above), so an invocation
// group holds outliers only (in a grid, one outlier kept 63 idle lanes waiting). The host
// swaps u_sum and u_next between rounds.
layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba8, binding = 0) writeonly uniform highp image2D u_output;
layout(rgba32f, binding = 1) uniform highp image2D u_plan;  // x: coneT, y: refine (1 or 0)
layout(rgba32f, binding = 2) uniform highp image2D u_sum;   // rgb: the samples' running sum
layout(rgba32f, binding = 3) uniform highp image2D u_next;  // a round's picture
layout(std430, binding = 4) buffer OutlierList {
    uvec3 u_listGroups;     // the listed pixels' dispatch (glDispatchComputeIndirect)
    uint u_listed;          // how many
    ivec2 u_list[];
};
uniform ivec2 u_tileOffset;     // tile origin in the image, row 0 = top
uniform int u_aaPass;           // -1: all at once; else the pass (above)
uniform int u_aaFloat;          // 1: the output is float: the picture images hold it
uniform int u_aaStage;          // 0: the picture; 1: a round of the outlier pass

void main() {
    bool outliers = u_aaStage == 1;
    bool listed = outliers && u_aaPass != 0;   // a listed pixel's samples
    ivec2 local = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(u_output);
    if (listed) {
        uint i = gl_WorkGroupID.x * 64u + gl_LocalInvocationIndex;
        if (i >= u_listed) return;
        local = u_list[i];
    }
    if (local.x >= size.x || local.y >= size.y) return;
    ivec2 pixel = u_tileOffset + local;
    // row 0 of the image is the top row; fragCoord counts from the bottom as gl_FragCoord does
    vec2 fragCoord = vec2(float(pixel.x) + 0.5, u_resolution.y - float(pixel.y) - 0.5);
    // one call each of aaRefine and aaSamples (each inlines the scene's code)
    bool all = u_aaPass < 0;
    int n = aaSide();
    float coneT;
    bool refine;
    if (outliers && !listed) {
        vec3 block[25];
        for (int k = 0; k < 25; k++) {
            ivec2 q = clamp(local + ivec2(k % 5 - 2, k / 5 - 2), ivec2(0), size - 1);
            block[k] = imageLoad(u_sum, q).rgb;
        }
        vec4 own = imageLoad(u_sum, local);
        if (own.a < 1.5 && aaNearOutlier(block, local, size)) {
            uint i = atomicAdd(u_listed, 1u);
            u_list[i] = local;
            atomicMax(u_listGroups.x, i / 64u + 1u);
        } else {
            imageStore(u_next, local, own);   // it keeps its colour
        }
        return;
    } else if (outliers) {
        coneT = imageLoad(u_plan, local).x;
        refine = true;
        n = u_aaOutlierSide;
    } else if (all || u_aaPass == 0) {
        refine = aaRefine(fragCoord, n, coneT);
    } else {
        vec4 plan = imageLoad(u_plan, local);
        coneT = plan.x;
        refine = plan.y > 0.5;
    }
    bool keep = all && !outliers && aaOutlierPass();   // what the outlier pass reads
    if (!outliers && (u_aaPass == 0 || keep)) {
        imageStore(u_plan, local, vec4(coneT, refine ? 1.0 : 0.0, 0.0, 0.0));
        if (u_aaPass == 0) return;
    }
    int count = refine ? n * n : 1;
    int k0 = all ? 0 : u_aaPass - 1;
    int k1 = all ? count : min(k0 + 1, count);
    vec3 color = vec3(0.0);
    if (!all && k0 > 0) color = outliers ? imageLoad(u_next, local).rgb
                                         : imageLoad(u_sum, local).rgb;
    color = aaSamples(fragCoord, n, refine, coneT, k0, k1, color);
    bool last = all || u_aaPass == n * n;
    vec4 stored = last ? vec4(color / float(count), outliers ? 2.0 : 1.0) : vec4(color, 0.0);
    if (last && u_aaFloat == 0) imageStore(u_output, local, vec4(stored.rgb, 1.0));
    if (outliers) imageStore(u_next, local, stored);
    else if (!all || keep) imageStore(u_sum, local, stored);
}
