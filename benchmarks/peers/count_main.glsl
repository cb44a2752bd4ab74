// Instrumented entry point: per pixel, how many times sceneSDF ran in each stage of sdfray's
// beauty pass (march, normal, shadows, AO). Uses the library's own functions, so the counts are
// those of the real shader. g_evals is incremented by the sceneSDF wrapper count.py inserts.
layout(local_size_x = 8, local_size_y = 8) in;
layout(std430, binding = 1) buffer Counts { uint counts[]; };

void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = ivec2(u_resolution);
    if (pixel.x >= size.x || pixel.y >= size.y) return;
    vec2 fragCoord = vec2(float(pixel.x) + 0.5, u_resolution.y - float(pixel.y) - 0.5);
    vec3 ro = u_camPos;
    vec3 rd = cameraRay(fragCoord);
    g_evals = 0;
    vec2 hit = march(ro, rd);
    uint marchN = uint(g_evals);
    uint normalN = 0u, shadowN = 0u, aoN = 0u;
    if (hit.x >= 0.0) {
        vec3 p = ro + rd * hit.x;
        g_evals = 0;
        vec3 n = getNormal(p);
        normalN = uint(g_evals);
        g_evals = 0;
        float sh = 0.0;
        for (int i = 0; i < u_lightCount; i++) sh += shadowFactor(i, p, n, lightDirection(i, p));
        shadowN = uint(g_evals);
        g_evals = 0;
        float ao = ambientOcclusion(p, n);
        aoN = uint(g_evals);
        if (sh + ao < -1.0) aoN += 1u;   // keep the calls alive
    }
    uint base = uint(4 * (pixel.y * size.x + pixel.x));
    counts[base] = marchN;
    counts[base + 1u] = normalN;
    counts[base + 2u] = shadowN;
    counts[base + 3u] = aoN;
}
