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

// The size of one pixel as an angle (radians, at the image centre): a ray's footprint at t
// is t * pixelAngle() wide.
float pixelAngle() {
    return 2.0 * tan(radians(u_fov) * 0.5) / u_resolution.y;
}

// The far plane: a ray ends where its depth along the view axis reaches u_maxDist. A cut at a
// distance along each ray is a sphere, whose trace on a floor curves the horizon; a plane's is a
// straight line.
float farDistance(vec3 rd) {
    vec3 forward = normalize(u_camTarget - u_camPos);
    return u_maxDist / max(dot(rd, forward), 1e-3);
}

// Where march() starts: 0, or a t the caller knows the ray to be clear of every surface up to
// (the anti-aliasing code sets it to the distance its pixel cone reached).
float marchStart = 0.0;

// Sphere tracing: step by the distance bound until it falls below u_hitEps.
// Over-relaxed (Keinert et al. 2014) when u_marchRelax > 1: step omega*h. Where the spheres of
// two samples stop overlapping (h_prev + h < step) the long step may have passed over a
// surface: go back to the plain step h_prev from the last sample (the safe fallback) and halve
// this ray's relaxation, which recovers by a tenth per good step (steep rays toward a plane
// would otherwise fail every other step). A ray that runs out of steps within a pixel's
// footprint of a surface hits it (rays grazing a silhouette crawl along it and used to show the
// sky there). Returns vec2(t, steps taken); t < 0 when the ray passes the far plane or runs out
// of steps away from any surface.
vec2 march(vec3 ro, vec3 rd) {
    float tmax = farDistance(rd);
    float t = marchStart;
    float relax = u_marchRelax;
    float omega = relax;
    float prevT = t;
    float prevH = 0.0;  // no previous sample to check against
    float h = 1e20;
    int steps = 0;
    for (int i = 0; i < u_maxSteps; i++) {
        steps = i + 1;
        h = sceneSDF(ro + rd * t).x;
        if (omega > 1.0 && prevH > 0.0 && prevH + h < t - prevT) {
            t = prevT + prevH;
            relax = 1.0 + 0.5 * (relax - 1.0);
            omega = 1.0;
            prevH = 0.0;
            continue;
        }
        if (h < u_hitEps) return vec2(t, float(steps));
        prevT = t;
        prevH = h;
        t += omega * h;
        relax = min(u_marchRelax, relax + 0.1 * (u_marchRelax - 1.0));
        omega = relax;
        if (t > tmax) break;
    }
    if (t <= tmax && h < t * pixelAngle()) return vec2(t, float(steps));
    return vec2(-1.0, float(steps));
}
