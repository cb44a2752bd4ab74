// Monte Carlo reference: physically based ground truth for the chapter's two approximations.
//   shadow  the visible fraction of each light seen from the shaded point: a point light of
//           radius r is a sphere of light (a directional one a disc of angular radius r),
//           sampled uniformly over the solid angle it covers; each shadow ray is sphere-traced
//           exactly (step h, no clamp, no penumbra heuristic) until it comes within
//           u_shadowHitEps of a surface (blocked) or reaches the light (seen). Lights are
//           weighted by luminance, as shadeSurface weights its shadow factor.
//   ao      the cosine-weighted fraction of the hemisphere around n that sees no surface
//           within u_refAoDistance.
// Random numbers come from an integer hash of (seed, pixel, sample, target): every sample is
// reproducible and batches of samples add up to the same sums in any split.

// The lights' sizes are u_lightRadius[i] (uniforms.glsl; directional lights: radians).

#define REF_SHADOW 1   // layers bit: light visibility
#define REF_AO 2       // layers bit: hemisphere visibility
// reference rays start this many hit epsilons off the surface along n, whatever the
// approximations' shading.shadow_offset (0, the chapter's ro = p, would start them inside)
#define REF_OFFSET 2.0

// PCG hash (one round of the PCG-RXS-M-XS permutation): a well-mixed uint from a uint
uint pcgHash(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// the top 24 bits as a float in [0, 1): exact in float32
float unitFloat(uint x) {
    return float(x >> 8u) * (1.0 / 16777216.0);
}

// two uniform numbers in [0, 1) for sample `s` of target `target` (a light, or the hemisphere)
// at this pixel
vec2 sampleRandom(vec2 fragCoord, int s, int target) {
    uint h = pcgHash(uint(s) * uint(MAX_LIGHTS + 1) + uint(target));
    h = pcgHash(uint(fragCoord.y) + h);
    h = pcgHash(uint(fragCoord.x) + h);
    h = pcgHash(uint(u_refSeed) + h);
    return vec2(unitFloat(h), unitFloat(pcgHash(h)));
}

// `local` (x, y tangent, z along w) in a frame around the unit vector w (Duff et al. 2017,
// "Building an orthonormal basis, revisited": no normalisation, no singular direction)
vec3 aroundAxis(vec3 w, vec3 local) {
    float s = w.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (s + w.z);
    float b = w.x * w.y * a;
    vec3 t = vec3(1.0 + s * w.x * w.x * a, s * b, -s * w.x);
    vec3 bt = vec3(b, s + w.y * w.y * a, -w.y);
    return local.x * t + local.y * bt + local.z * w;
}

// a direction uniform over the solid angle of the cone around w with cos(half angle) cosMax
vec3 sampleCone(vec3 w, float cosMax, vec2 u) {
    float cosT = 1.0 - u.x * (1.0 - cosMax);
    float sinT = sqrt(max(0.0, 1.0 - cosT * cosT));
    float phi = 6.28318530718 * u.y;
    return aroundAxis(w, vec3(cos(phi) * sinT, sin(phi) * sinT, cosT));
}

// a direction over the hemisphere around n, with density cos(angle to n) / pi
vec3 sampleCosineHemisphere(vec3 n, vec2 u) {
    float r = sqrt(u.x);
    float phi = 6.28318530718 * u.y;
    return aroundAxis(n, vec3(r * cos(phi), r * sin(phi), sqrt(max(0.0, 1.0 - u.x))));
}

// a shadow ray toward a random point of light i's disc as seen from p: vec4(direction, the
// distance to the light's surface along it). Radius 0: the centre, as lightDirection.
vec4 sampleLight(int i, vec3 p, vec2 u) {
    vec4 L = u_lightPos[i];
    float r = u_lightRadius[i];
    if (L.w > 0.5) {
        vec3 toCentre = L.xyz - p;
        float d = length(toCentre);
        vec3 w = toCentre / d;
        if (r <= 0.0) return vec4(w, d);
        if (d <= r) return vec4(w, 0.0);  // inside the light: nothing in between
        vec3 dir = sampleCone(w, sqrt(max(0.0, 1.0 - r * r / (d * d))), u);
        float b = dot(toCentre, dir);  // the nearer crossing of the light's sphere
        return vec4(dir, b - sqrt(max(0.0, b * b - d * d + r * r)));
    }
    vec3 w = -normalize(L.xyz);
    if (r <= 0.0) return vec4(w, u_shadowMaxDist);
    return vec4(sampleCone(w, cos(r), u), u_shadowMaxDist);
}

// 1 when the ray from ro along dir reaches maxt without coming within u_shadowHitEps of a
// surface, else 0. A ray still crawling along a surface after u_refSteps steps counts as
// blocked (it grazes the surface within a few epsilons: in its shadow for any purpose).
float visibleTo(vec3 ro, vec3 dir, float maxt) {
    float t = 0.0;
    for (int i = ZERO; i < u_refSteps; i++) {
        if (t >= maxt) return 1.0;
        float h = sceneSDF(ro + dir * t).x;
        if (h < u_shadowHitEps) return 0.0;
        t += h;
    }
    return t >= maxt ? 1.0 : 0.0;
}

// Samples first .. first + count - 1 at the shaded point p (normal n) of this pixel:
// vec3(sum of the luminance-weighted light visibility, sum of the hemisphere visibility,
// count). The layers bits pick what is computed (the other sum stays 0). One loop over every
// (sample, target) pair, so the scene is inlined once.
vec3 referenceSums(vec3 p, vec3 n, vec2 fragCoord, int first, int count, int layers) {
    vec3 ro = p + n * (REF_OFFSET * u_hitEps);
    float weight = 0.0;
    for (int i = 0; i < u_lightCount; i++) weight += luminance(u_lightColor[i]);
    float shadowSum = 0.0;
    float aoSum = 0.0;
    int targets = u_lightCount + 1;  // each light, then the hemisphere
    for (int j = ZERO; j < count * targets; j++) {
        int target = j % targets;
        bool hemisphere = target == u_lightCount;
        if ((layers & (hemisphere ? REF_AO : REF_SHADOW)) == 0) continue;
        vec2 u = sampleRandom(fragCoord, first + j / targets, target);
        vec4 ray = hemisphere ? vec4(sampleCosineHemisphere(n, u), u_refAoDistance)
                              : sampleLight(target, p, u);
        float v = visibleTo(ro, ray.xyz, ray.w);
        if (hemisphere) {
            aoSum += v;
        } else {
            shadowSum += luminance(u_lightColor[target]) / weight * v;
        }
    }
    // no light (or only black ones): fully lit, as shadeSurface says
    if ((layers & REF_SHADOW) != 0 && !(weight > 0.0)) shadowSum = float(count);
    return vec3(shadowSum, aoSum, float(count));
}

// The reference sums of one pixel (referenceSums at its camera ray's hit); vec3(0) where the
// ray hits nothing, so the third component tells hits (count) from misses (0).
vec3 referencePixel(vec2 fragCoord, int first, int count, int layers) {
    vec3 rd = cameraRay(fragCoord);
    vec2 hit = march(u_camPos, rd);
    if (hit.x < 0.0) return vec3(0.0);
    vec3 p = u_camPos + rd * hit.x;
    return referenceSums(p, getNormal(p), fragCoord, first, count, layers);
}
