// The chapter's six techniques, one function each, with the chapter's names and defaults.

// Normals from the SDF gradient: central differences, six taps, eps = 0.001.
#if UNROLL_NORMALS
// Small scenes: the chapter's code as written (the compiler inlines sceneSDF six times).
vec3 getNormal(vec3 p) {
    float eps = u_normalEps;
    return normalize(vec3(
        sceneSDF(p + vec3(eps, 0.0, 0.0)).x - sceneSDF(p - vec3(eps, 0.0, 0.0)).x,
        sceneSDF(p + vec3(0.0, eps, 0.0)).x - sceneSDF(p - vec3(0.0, eps, 0.0)).x,
        sceneSDF(p + vec3(0.0, 0.0, eps)).x - sceneSDF(p - vec3(0.0, 0.0, eps)).x
    ));
}
#else
// Large scenes: the same six taps as one loop (axis i/2, sign + then -), so sceneSDF is
// inlined once, not six times; ZERO keeps the compiler from unrolling it. Same sums:
// n.x = sceneSDF(p + eps*x) - sceneSDF(p - eps*x), and so on.
vec3 getNormal(vec3 p) {
    float eps = u_normalEps;
    vec3 n = vec3(0.0);
    for (int i = ZERO; i < 6; i++) {
        // tap i: along axis i/2, + then -; a unit vector, not n[axis], so nothing is indexed
        // dynamically (which some GPUs do through local memory)
        int axis = i / 2;
        float s = (i % 2 == 0) ? 1.0 : -1.0;
        vec3 dir = s * vec3(float(axis == 0), float(axis == 1), float(axis == 2));
        n += dir * sceneSDF(p + dir * eps).x;
    }
    return normalize(n);
}
#endif

// Lambert: brightness depends only on the angle between normal and light.
float diffuseLambert(vec3 n, vec3 lightDir) {
    return max(dot(n, lightDir), 0.0);
}

// Blinn-Phong: half vector between light and view; shininess tightens the highlight.
float specularBlinnPhong(vec3 n, vec3 lightDir, vec3 viewDir, float shininess) {
    vec3 halfDir = normalize(lightDir + viewDir);
    return pow(max(dot(n, halfDir), 0.0), shininess);
}

// Soft shadow: march toward the light; k*h/t tracks the closest near miss.
float softShadow(vec3 ro, vec3 rd, float mint, float maxt, float k) {
    float res = 1.0;
    float t = mint;
    for (int i = 0; i < u_shadowSteps; i++) {
        float h = sceneSDF(ro + rd * t).x;
        res = min(res, k * h / t);
        t += clamp(h, u_shadowMinStep, u_shadowMaxStep);
        if (h < u_shadowHitEps || t > maxt) break;
    }
    return clamp(res, 0.0, 1.0);
}

// Hard shadow: the same march, but any hit is full shadow.
float hardShadow(vec3 ro, vec3 rd, float mint, float maxt) {
    float t = mint;
    for (int i = 0; i < u_shadowSteps; i++) {
        float h = sceneSDF(ro + rd * t).x;
        if (h < u_shadowHitEps) return 0.0;
        t += clamp(h, u_shadowMinStep, u_shadowMaxStep);
        if (t > maxt) break;
    }
    return 1.0;
}

// Ambient occlusion: step out along the normal; where the SDF grows slower than expected,
// nearby geometry occludes.
float ambientOcclusion(vec3 p, vec3 n) {
    float occ = 0.0;
    float scale = 1.0;
    for (int i = 0; i < u_aoSamples; i++) {
        float h = u_aoStart + u_aoStep * float(i);
        float d = sceneSDF(p + n * h).x;
        occ += (h - d) * scale;
        scale *= u_aoDecay;
    }
    return clamp(1.0 - u_aoStrength * occ, 0.0, 1.0);
}

// Exponential fog: the fraction of the fog colour seen through `distance` of fog.
float fogAmount(float distance, float density) {
    return 1.0 - exp(-density * distance);
}
vec3 applyFog(vec3 color, vec3 fogColor, float distance, float density) {
    return mix(color, fogColor, fogAmount(distance, density));
}

// Direction to light i from p (unit) and the distance a shadow ray may travel.
vec4 lightDirection(int i, vec3 p) {
    vec4 L = u_lightPos[i];
    if (L.w > 0.5) {
        vec3 toLight = L.xyz - p;
        float dist = length(toLight);
        return vec4(toLight / dist, dist);
    }
    return vec4(-normalize(L.xyz), u_shadowMaxDist);
}

float shadowFactor(int i, vec3 p, vec3 n, vec4 light) {
    if (!featureOn(FEATURE_SHADOWS)) return 1.0;
    // start just off the surface: the hit point may lie up to u_hitEps inside it
    vec3 ro = p + n * (u_shadowOffset * u_hitEps);
    if (featureOn(FEATURE_HARD_SHADOWS)) return hardShadow(ro, light.xyz, u_shadowMint, light.w);
    return softShadow(ro, light.xyz, u_shadowMint, light.w, u_lightK[i]);
}

// Every term of the lighting at a hit, kept apart so the view modes can show each alone.
// diffuse and specular are weighted by each light's colour * intensity (so a dim fill light
// counts for less than the key light); shadow is averaged with the same weights.
struct Lighting {
    vec3 color;      // linear colour before fog
    vec3 diffuse;    // sum over lights of lightColor * Lambert term (no albedo, no shadow)
    vec3 specular;   // sum over lights of lightColor * material specular * Blinn-Phong term
    float shadow;    // mean shadow factor over lights, weighted by light luminance
    float ao;
};

float luminance(vec3 c) {
    return dot(c, vec3(0.2126, 0.7152, 0.0722));
}

Lighting shadeSurface(vec3 p, vec3 n, vec3 rd, Surface s) {
    Lighting r = Lighting(vec3(0.0), vec3(0.0), vec3(0.0), 0.0, 1.0);
    vec3 viewDir = -rd;
    if (featureOn(FEATURE_AO)) r.ao = ambientOcclusion(p, n);
    r.color = s.color * u_ambient * r.ao;
    float shadowWeight = 0.0;
    for (int i = 0; i < u_lightCount; i++) {
        vec4 light = lightDirection(i, p);
        float sh = shadowFactor(i, p, n, light);
        float dif = featureOn(FEATURE_DIFFUSE) ? diffuseLambert(n, light.xyz) : 0.0;
        float spe = featureOn(FEATURE_SPECULAR) ? specularBlinnPhong(n, light.xyz, viewDir, s.shininess) : 0.0;
        r.color += u_lightColor[i] * sh * (s.color * dif + s.specular * spe);
        r.diffuse += u_lightColor[i] * dif;
        r.specular += u_lightColor[i] * (s.specular * spe);
        float w = luminance(u_lightColor[i]);
        r.shadow += w * sh;
        shadowWeight += w;
    }
    r.shadow = shadowWeight > 0.0 ? r.shadow / shadowWeight : 1.0;
    return r;
}

vec3 gammaCorrect(vec3 color) {
    return pow(clamp(color, 0.0, 1.0), vec3(1.0 / u_gamma));
}
