// Headless entry point: one invocation per pixel of a tile. NOT PORTABLE to GLSL ES 3.00
// (compute shaders and images need ES 3.10); the browser uses main_fragment.glsl.
//
// u_aaPass < 0: a pixel's whole colour in one dispatch. Else one sample per dispatch: pass 0,
// over the tile, plans every pixel (coneT, refine) into u_plan, shades a pixel that takes one
// sample and stores it, and lists those that take n x n in PixelList (sizing the dispatches
// that follow); pass p then shades sample p - 1 of each listed pixel, one invocation each,
// into the running sum in u_sum, and pass n * n stores the mean (in u_output unless the output
// is float, and in u_sum). The arithmetic and its order are renderAA's, so the picture is the
// same bytes. Why: llvmpipe ends every loop of a shader invocation (8 lanes) once all its
// loops together have run 65535 iterations (Mesa's LP_MAX_TGSI_LOOP_ITERATIONS, shared by
// every loop), which 16 samples of a large scene exceed: whole blocks of pixels came out with
// their shadow searches cut short. (Over the whole tile, each pass cost about as much as a
// frame of one sample even where few pixels had work: listed, only those pixels run.)
//
// u_aaStage 1 is a round of the outlier pass (outliers.glsl) over the picture in u_sum (rgb,
// and a = 2 where an earlier round shaded it): main_outliers.glsl lists the pixels of the
// outliers' neighbourhoods (and copies the others to u_next), and here the listed pixels shade
// their samples into u_next (u_aaPass -1: all of them at once; p: sample p - 1, as above). The
// host swaps u_sum and u_next between rounds. The list is pixel_list.glsl's.
layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba8, binding = 0) writeonly uniform highp image2D u_output;
layout(rgba32f, binding = 1) uniform highp image2D u_plan;  // x: coneT, y: refine (1 or 0)
layout(rgba32f, binding = 2) uniform highp image2D u_sum;   // rgb: the samples' running sum
layout(rgba32f, binding = 3) uniform highp image2D u_next;  // a round's picture
uniform ivec2 u_tileOffset;     // tile origin in the image, row 0 = top
uniform ivec2 u_tileSize;       // its size (the images can be larger: render/gl.py)
uniform int u_aaPass;           // -1: all at once; else the pass (above)
uniform int u_aaFloat;          // 1: the output is float: the picture images hold it
uniform int u_aaStage;          // 0: the picture; 1: a round of the outlier pass

void main() {
    bool outliers = u_aaStage == 1;
    bool listed = u_aaPass > 0 || outliers;   // a listed pixel's samples
    ivec2 local = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = u_tileSize;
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
    bool keep = all && !outliers && aaOutlierPass();   // what the outlier pass reads
    int n = aaSide();
    float coneT;
    bool refine;
    if (outliers) {
        coneT = imageLoad(u_plan, local).x;
        refine = true;
        n = u_aaOutlierSide;
    } else if (!listed) {
        refine = aaRefine(fragCoord, n, coneT);
        if (!all || keep) imageStore(u_plan, local, vec4(coneT, refine ? 1.0 : 0.0, 0.0, 0.0));
        if (!all && refine) {
            listPixel(local);
            return;
        }
    } else {
        coneT = imageLoad(u_plan, local).x;
        refine = true;
    }
    int count = refine ? n * n : 1;
    int k0 = listed && !all ? u_aaPass - 1 : 0;
    int k1 = all ? count : min(k0 + 1, count);
    vec3 color = vec3(0.0);
    if (k0 > 0) color = outliers ? imageLoad(u_next, local).rgb : imageLoad(u_sum, local).rgb;
    color = aaSamples(fragCoord, n, refine, coneT, k0, k1, color);
    bool last = k1 == count;
    vec4 stored = last ? vec4(color / float(count), outliers ? 2.0 : 1.0) : vec4(color, 0.0);
    if (last && u_aaFloat == 0) imageStore(u_output, local, vec4(stored.rgb, 1.0));
    if (outliers) imageStore(u_next, local, stored);
    else if (!all || keep) imageStore(u_sum, local, stored);
}
