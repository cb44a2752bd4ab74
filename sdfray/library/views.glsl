// View modes: one int uniform picks what a pixel shows; switching never recompiles.
// Every view but beauty writes its value linearly (no gamma), so a pixel reads back as the number:
//   beauty    the lit picture (gamma-corrected)     normals   n*0.5+0.5 (red +X, green +Y, blue +Z)
//   diffuse   sum of lightColor*max(dot(n,l),0)     specular  sum of lightColor*specular*pow(...)
//   shadow    shadow factor (1 = lit), mean over lights weighted by their luminance
//   ao        ambient occlusion factor (1 = open)   fog       fog amount 1-exp(-density*t)
//   depth     t / u_depthMax (misses: 1)            steps     march iterations, log scale, heat ramp
//   material  a distinct colour per material id (misses: black)
//   shadow-error, ao-error   the approximation minus the Monte Carlo reference (montecarlo.glsl,
//             u_refSamples samples per frame) as a blue-white-red map, saturating at
//             +-u_errorRange, with a colour bar at the right edge (misses: black)
// A view of a feature that is toggled off shows that feature's neutral value (0 or 1).
// (VIEW_BEAUTY, VIEW_NORMALS, ...: generated from the view modes declared in Python)

// a cold-to-hot ramp for the steps view: black, blue, magenta, orange, yellow
vec3 heatRamp(float x) {
    x = clamp(x, 0.0, 1.0);
    return clamp(vec3(1.5 * x, 2.0 * x - 0.75, 0.5 + 1.5 * x - 2.5 * x * x), 0.0, 1.0) * min(1.0, 6.0 * x);
}

// distinct colours for material ids (golden-ratio hue walk)
vec3 materialColor(float id) {
    float hue = fract(id * 0.618034 + 0.1);
    vec3 k = clamp(abs(fract(vec3(hue) + vec3(0.0, 2.0 / 3.0, 1.0 / 3.0)) * 6.0 - 3.0) - 1.0, 0.0, 1.0);
    return mix(vec3(1.0), k, 0.7);
}

// Signed error as colour: blue where the approximation is darker than the reference (x < 0),
// red where it is brighter, near-white where they agree; |x| >= 1 is full colour.
vec3 errorRamp(float x) {
    x = clamp(x, -1.0, 1.0);
    vec3 c = x < 0.0 ? vec3(0.23, 0.30, 0.75) : vec3(0.71, 0.02, 0.15);
    return mix(vec3(0.95), c, abs(x));
}

// The error views' colour bar: a strip along the right edge from -u_errorRange (bottom) to
// +u_errorRange (top) over the middle 80% of the height, black at zero.
bool inColorBar(vec2 fragCoord) {
    float w = max(3.0, floor(u_resolution.y / 30.0));
    return fragCoord.x > u_resolution.x - 2.0 * w && fragCoord.x < u_resolution.x - w
        && fragCoord.y > 0.1 * u_resolution.y && fragCoord.y < 0.9 * u_resolution.y;
}
vec3 colorBar(vec2 fragCoord) {
    float halfHeight = 0.4 * u_resolution.y;
    float y = fragCoord.y - 0.5 * u_resolution.y;
    if (abs(y) <= 0.5) return vec3(0.0);
    return errorRamp(y / halfHeight);
}

// March steps on a log scale: 1 step -> 0, u_maxSteps -> 1, so the few steps of a ray that
// hits head-on and the many of one that grazes a silhouette are both visible.
float stepsScale(float steps) {
    return log(max(steps, 1.0)) / log(max(float(u_maxSteps), 2.0));
}

// ---- the slice view: the distance field on a plane, seen head-on ----------------------------
// The plane is x, y or z = u_sliceOffset (u_sliceAxis 0, 1, 2); the picture is centred on the
// camera's target and as tall as the 3D view is at the target's distance. Looking at the x plane
// from +x (right is -z), the y plane from +y (up is -z), the z plane from +z.
float sliceHalfHeight() {
    return length(u_camPos - u_camTarget) * tan(radians(u_fov) * 0.5);
}
vec3 slicePoint(vec2 fragCoord) {
    vec2 q = (2.0 * fragCoord - u_resolution) / u_resolution.y * sliceHalfHeight();
    vec3 c = u_camTarget;
    if (u_sliceAxis == 0) return vec3(u_sliceOffset, c.y + q.y, c.z - q.x);
    if (u_sliceAxis == 2) return vec3(c.x + q.x, c.y + q.y, u_sliceOffset);
    return vec3(c.x + q.x, u_sliceOffset, c.z - q.y);
}
// Orange outside, blue inside, fading with distance; a dark contour line every u_sliceSpacing
// (about a pixel wide: pixel = the world size of one pixel) and the surface (d = 0) in white.
vec3 sliceColor(float d, float pixel) {
    vec3 base = d > 0.0 ? vec3(0.90, 0.60, 0.30) : vec3(0.35, 0.60, 0.90);
    base *= 0.6 + 0.4 * exp(-abs(d) / (10.0 * u_sliceSpacing));
    float k = abs(d) / u_sliceSpacing;
    float line = abs(k - floor(k + 0.5)) * u_sliceSpacing / pixel;  // pixels to the nearest one
    base *= mix(0.45, 1.0, clamp(line - 0.5, 0.0, 1.0));
    return mix(vec3(1.0), base, clamp(abs(d) / pixel - 1.0, 0.0, 1.0));
}
vec3 sliceView(vec2 fragCoord) {
    float pixel = 2.0 * sliceHalfHeight() / u_resolution.y;
    return sliceColor(sceneSDF(slicePoint(fragCoord)).x, pixel);
}

// A surface that faces away from every light has no shadow to judge: the shadow-error view
// draws it dark grey, as the approximations table leaves it out.
bool facesALight(vec3 p, vec3 n) {
    for (int i = 0; i < u_lightCount; i++)
        if (dot(n, lightDirection(i, p).xyz) > 0.0) return true;
    return false;
}

vec3 renderPixel(vec2 fragCoord) {
    if (u_view == VIEW_SLICE) return sliceView(fragCoord);
    bool errorView = u_view == VIEW_SHADOW_ERROR || u_view == VIEW_AO_ERROR;
    if (errorView && inColorBar(fragCoord)) return colorBar(fragCoord);
    vec3 ro = u_camPos;
    vec3 rd = cameraRay(fragCoord);
    vec2 hit = march(ro, rd);
    float t = hit.x;
    if (u_view == VIEW_STEPS) return heatRamp(stepsScale(hit.y));
    bool fogOn = featureOn(FEATURE_FOG);
    if (t < 0.0) {
        if (u_view == VIEW_FOG) return vec3(fogOn ? fogAmount(u_maxDist, u_fogDensity) : 0.0);
        if (u_view == VIEW_DEPTH) return vec3(1.0);
        if (u_view != VIEW_BEAUTY) return vec3(0.0);
        return gammaCorrect(skyColor());
    }
    vec3 p = ro + rd * t;
    if (u_view == VIEW_DEPTH) return vec3(clamp(t / u_depthMax, 0.0, 1.0));
    if (u_view == VIEW_FOG) return vec3(fogOn ? fogAmount(t, u_fogDensity) : 0.0);
    vec3 n = getNormal(p);
    if (u_view == VIEW_NORMALS) return n * 0.5 + 0.5;
    Surface s = sceneMaterial(p);
    if (u_view == VIEW_MATERIAL) return materialColor(s.id);
    Lighting L = shadeSurface(p, n, rd, s);
    if (u_view == VIEW_DIFFUSE) return clamp(L.diffuse, 0.0, 1.0);
    if (u_view == VIEW_SPECULAR) return clamp(L.specular, 0.0, 1.0);
    if (u_view == VIEW_SHADOW) return vec3(L.shadow);
    if (u_view == VIEW_AO) return vec3(L.ao);
    if (errorView) {
        bool ao = u_view == VIEW_AO_ERROR;
        if (!ao && !facesALight(p, n)) return vec3(0.3);
        vec3 ref = referenceSums(p, n, fragCoord, 0, u_refSamples, ao ? REF_AO : REF_SHADOW);
        float approx = ao ? L.ao : L.shadow;
        return errorRamp((approx - (ao ? ref.y : ref.x) / ref.z) / u_errorRange);
    }
    vec3 color = fogOn ? applyFog(L.color, u_fogColor, t, u_fogDensity) : L.color;
    return gammaCorrect(fadeToSky(color, rd, t));
}
