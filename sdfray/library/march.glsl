// Camera rays and sphere tracing.

// Ray direction through fragCoord (pixels, origin bottom-left, y up, as gl_FragCoord).
// Right-handed (a camera on +z sees +x on the right): right = normalize(cross(forward, up)),
// up' = cross(right, forward).
vec3 cameraRay(vec2 fragCoord) {
    vec3 forward = normalize(u_camTarget - u_camPos);
    vec3 right = normalize(cross(forward, u_camUp));
    vec3 up = cross(right, forward);
    vec2 uv = (2.0 * fragCoord - u_resolution) / u_resolution.y;
    float focal = 1.0 / tan(radians(u_fov) * 0.5);
    return normalize(uv.x * right + uv.y * up + focal * forward);
}

// Sphere tracing: step by the distance bound until it falls below u_hitEps.
// Returns vec2(t, steps taken); t < 0 when the ray leaves the scene (u_maxDist) or runs out of steps.
vec2 march(vec3 ro, vec3 rd) {
    float t = 0.0;
    int steps = 0;
    for (int i = 0; i < u_maxSteps; i++) {
        steps = i + 1;
        float h = sceneSDF(ro + rd * t).x;
        if (h < u_hitEps) return vec2(t, float(steps));
        t += h;
        if (t > u_maxDist) break;
    }
    return vec2(-1.0, float(steps));
}
