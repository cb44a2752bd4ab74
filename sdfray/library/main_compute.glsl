// Headless entry point: one invocation per pixel of a tile. NOT PORTABLE to GLSL ES 3.00
// (compute shaders and images need ES 3.10); the browser uses main_fragment.glsl.
//
// u_aaPass < 0: a pixel's whole colour in one dispatch (renderAA). Else its samples one
// dispatch each: pass 0 plans the pixel (coneT, refine) into u_plan, pass p shades sample
// p - 1 into the running sum in u_sum, and pass n * n stores the mean (in u_output, or for
// float output in u_sum). The arithmetic and its order are renderAA's, so the picture is the
// same bytes. Why: llvmpipe ends every loop of a shader invocation (8 lanes) once all its
// loops together have run 65535 iterations (Mesa's LP_MAX_TGSI_LOOP_ITERATIONS, shared by
// every loop), which 16 samples of a large scene exceed: whole blocks of pixels came out with
// their shadow searches cut short.
layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba8, binding = 0) writeonly uniform highp image2D u_output;
layout(rgba32f, binding = 1) uniform highp image2D u_plan;  // x: coneT, y: refine (1 or 0)
layout(rgba32f, binding = 2) uniform highp image2D u_sum;   // rgb: the samples' running sum
uniform ivec2 u_tileOffset;     // tile origin in the image, row 0 = top
uniform int u_aaPass;           // -1: all at once; else the pass (above)
uniform int u_aaFloat;          // 1: the last pass leaves the mean in u_sum (float output)

void main() {
    ivec2 local = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(u_output);
    if (local.x >= size.x || local.y >= size.y) return;
    ivec2 pixel = u_tileOffset + local;
    // row 0 of the image is the top row; fragCoord counts from the bottom as gl_FragCoord does
    vec2 fragCoord = vec2(float(pixel.x) + 0.5, u_resolution.y - float(pixel.y) - 0.5);
    // one call each of aaRefine and aaSamples (each inlines the scene's code)
    bool all = u_aaPass < 0;
    int n = aaSide();
    float coneT;
    bool refine;
    if (all || u_aaPass == 0) {
        refine = aaRefine(fragCoord, n, coneT);
    } else {
        vec4 plan = imageLoad(u_plan, local);
        coneT = plan.x;
        refine = plan.y > 0.5;
    }
    if (u_aaPass == 0) {
        imageStore(u_plan, local, vec4(coneT, refine ? 1.0 : 0.0, 0.0, 0.0));
        return;
    }
    int count = refine ? n * n : 1;
    int k0 = all ? 0 : u_aaPass - 1;
    int k1 = all ? count : min(k0 + 1, count);
    vec3 color = all || k0 == 0 ? vec3(0.0) : imageLoad(u_sum, local).rgb;
    color = aaSamples(fragCoord, n, refine, coneT, k0, k1, color);
    bool last = all || u_aaPass == n * n;
    if (last && u_aaFloat == 0) imageStore(u_output, local, vec4(color / float(count), 1.0));
    else imageStore(u_sum, local, last ? vec4(color / float(count), 1.0) : vec4(color, 0.0));
}
