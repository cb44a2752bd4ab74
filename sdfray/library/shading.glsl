// The chapter's six techniques, one function each, with the chapter's names and defaults, and
// beside them the better techniques the library uses by default (each a toggle; off, or
// Shading.chapter(), gives the chapter's code): getNormalTetra, softShadowImproved,
// softShadowTwoSided, ambientOcclusionCone, exact sRGB output and tone mapping.

// Normals from the SDF gradient: central differences, six taps, eps = 0.001.
#if UNROLL_NORMALS
// Small scenes: the chapter's code as written (the compiler inlines sceneSDF six times).
vec3 getNormalCentral(vec3 p) {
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
vec3 getNormalCentral(vec3 p) {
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

// Tetrahedral normals: four taps at the corners of a tetrahedron, each eps from p
// (0.57735 = 1/sqrt(3)); their weighted sum is the gradient, from 4 sceneSDF calls, not 6.
#if UNROLL_NORMALS
vec3 getNormalTetra(vec3 p) {
    float eps = u_normalEps * 0.57735027;
    vec2 k = vec2(1.0, -1.0);
    return normalize(k.xyy * sceneSDF(p + k.xyy * eps).x + k.yyx * sceneSDF(p + k.yyx * eps).x +
                     k.yxy * sceneSDF(p + k.yxy * eps).x + k.xxx * sceneSDF(p + k.xxx * eps).x);
}
#else
// the same four taps as one loop (sceneSDF inlined once): corner i is (+-1, +-1, +-1) with
// the signs of k.xyy, k.yyx, k.yxy, k.xxx in that order
vec3 getNormalTetra(vec3 p) {
    float eps = u_normalEps * 0.57735027;
    vec3 n = vec3(0.0);
    for (int i = ZERO; i < 4; i++) {
        vec3 e = vec3(i == 0 || i == 3 ? 1.0 : -1.0, i == 2 || i == 3 ? 1.0 : -1.0,
                      i == 1 || i == 3 ? 1.0 : -1.0);
        n += e * sceneSDF(p + e * eps).x;
    }
    return normalize(n);
}
#endif

// The normal: tetrahedral taps when that toggle is on, else the chapter's central differences.
vec3 getNormal(vec3 p) {
    if (featureOn(FEATURE_TETRA_NORMALS)) return getNormalTetra(p);
    return getNormalCentral(p);
}

// Lambert: brightness depends only on the angle between normal and light.
float diffuseLambert(vec3 n, vec3 lightDir) {
    return max(dot(n, lightDir), 0.0);
}

// Blinn-Phong: half vector between light and view; shininess tightens the highlight.
float specularBlinnPhong(vec3 n, vec3 lightDir, vec3 viewDir, float shininess) {
    vec3 halfDir = normalize(lightDir + viewDir);
    return pow(max(dot(n, halfDir), 0.0), shininess);
}

// The largest shadow step at t: the chapter's fixed clamp (0.1) until growth * t passes it. With
// a fixed clamp 64 steps travel at most 6.4 units (a long shadow ends short of max t); a step
// that grows with t keeps the same angular spacing of samples seen from the shaded point
// (what k*h/t measures) and reaches max t = 20 in about 41 steps. Either clamp caps the step at
// h, above the minimum step (0.02, the chapter's too: an occluder thinner than that may be
// stepped over). growth 0 is the chapter's code.
float shadowMaxStep(float t) {
    return max(u_shadowMaxStep, u_shadowStepGrowth * t);
}

// Soft shadow: march toward the light; k*h/t tracks the closest near miss.
float softShadow(vec3 ro, vec3 rd, float mint, float maxt, float k) {
    float res = 1.0;
    float t = mint;
    for (int i = 0; i < u_shadowSteps; i++) {
        float h = sceneSDF(ro + rd * t).x;
        res = min(res, k * h / t);
        t += clamp(h, u_shadowMinStep, shadowMaxStep(t));
        if (h < u_shadowHitEps || t > maxt) break;
    }
    return clamp(res, 0.0, 1.0);
}

// Improved soft shadow: the closest approach lies between two samples, not at one. The spheres
// of the previous sample (radius ph, a step s back) and this one (radius h) meet on a circle
// y = (h^2 - ph^2 + s^2) / (2 s) back along the ray, of radius d = sqrt(h^2 - y^2):
// res = min(res, d / (w (t - y))), w = 1/k. With the step s = ph this is iq's (2018)
// y = h^2/(2 ph); the steps here are clamped (s != ph near surfaces and in open space), where
// h^2/(2 ph) puts the circle outside both spheres and shadows lit points, so the general form is
// used. The circle counts only where it lies between the two samples (0 < y < s, and y < h):
// where the step was longer than ph (the min step) the spheres may barely touch and the circle
// shrinks to a point although nothing is near (dark dots on lit spheres), and on a ray moving
// straight away from a surface (h = ph + s) the spheres touch behind the previous sample, d = 0
// (single shadowed pixels on lit faces). Such a sample counts as the chapter's k*h/t.
// A hit is full shadow (the chapter's k*h/t leaves k*h_hit/t, a few 1/255 that the output
// curve lifts into visible dots in contact shadows). Near instance sets a step is the grid's
// lower bound, far below the true distance where a ray leaves a heap, so the penumbra reads
// sceneShadowSDF's second value, the nearest copy found (the chapter's loop keeps sceneSDF).
float softShadowImproved(vec3 ro, vec3 rd, float mint, float maxt, float k) {
    float res = 1.0;
    float ph = 0.0;  // no previous sample yet
    float s = 0.0;   // the step from it
    float t = mint;
    for (int i = 0; i < u_shadowSteps; i++) {
        vec2 hp = sceneShadowSDF(ro + rd * t, res * t / k);  // (step, penumbra distance)
        float h = hp.y;
        if (hp.x < u_shadowHitEps) return 0.0;
        float y = s > 0.0 && s <= ph ? (h * h - ph * ph + s * s) / (2.0 * s) : 0.0;
        if (y <= 0.0 || y >= min(s, h)) y = 0.0;
        float d = sqrt(h * h - y * y);
        res = min(res, k * d / max(t - y, 1e-6));
        ph = h;
        s = clamp(hp.x, u_shadowMinStep, shadowMaxStep(t));
        t += s;
        if (t > maxt) break;
    }
    return clamp(res, 0.0, 1.0);
}

// The visible fraction of a disc light whose centre lies s radii outside an occluder's edge
// (1: all of it, 0: half, -1: none), with the edge taken as straight across the disc: the
// disc's area beyond a chord, (asin s + s sqrt(1 - s^2)) / pi + 1/2. asin is a polynomial
// (Abramowitz & Stegun 4.4.46: pi/2 - sqrt(1 - a) * poly(a), error <= 2e-8), not the driver's,
// whose error (1e-4 on llvmpipe) would change pixels between backends.
float discVisible(float s) {
    float a = min(abs(s), 1.0);
    float poly = -0.0012624911;
    poly = poly * a + 0.0066700901;
    poly = poly * a - 0.0170881256;
    poly = poly * a + 0.0308918810;
    poly = poly * a - 0.0501743046;
    poly = poly * a + 0.0889789874;
    poly = poly * a - 0.2145988016;
    poly = poly * a + 1.5707963050;
    float asinA = 1.5707963268 - sqrt(1.0 - a) * poly;
    float f = 0.5 + (asinA + a * sqrt(1.0 - a * a)) * 0.318309886;
    return s < 0.0 ? 1.0 - f : f;
}

// Where a shadow ray is inside an occluder at q: SHADOW_PROBES points around q, across the ray,
// at the radius r of the light's footprint there (t/k). If the occluder's edge crosses that
// circle at e from q, the probe beyond it by the most is r - e outside, so -e/r is how far
// inside the edge q lies in units of the light's radius (below -1: all of it hidden; at least
// -1 - max h / r where every probe is still inside, a thin plate's shadow as well as a block's).
// The directions are a table, not cos and sin, whose error is the driver's.
#define SHADOW_PROBES 8
const vec2 SHADOW_PROBE_DIRS[SHADOW_PROBES] = vec2[SHADOW_PROBES](
    vec2(1.0, 0.0), vec2(0.70710678, 0.70710678), vec2(0.0, 1.0), vec2(-0.70710678, 0.70710678),
    vec2(-1.0, 0.0), vec2(-0.70710678, -0.70710678), vec2(0.0, -1.0), vec2(0.70710678, -0.70710678));
float shadowProbes(vec3 q, vec3 rd, float r) {
    vec3 u = normalize(cross(rd, abs(rd.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0)));
    vec3 v = cross(rd, u);
    float far = -1e30;
    for (int j = 0; j < SHADOW_PROBES; j++) {
        vec2 c = SHADOW_PROBE_DIRS[j];
        far = max(far, sceneSDF(q + r * (c.x * u + c.y * v)).x);
    }
    return far / r - 1.0;
}

// Two-sided soft shadow: the improved shadow's closest approach, but a hit no longer ends the
// ray. k*h/t clamped at 0 draws the whole penumbra outside the hard shadow's edge, so a point
// on that edge reads 0 where half an area light is still seen, and the shadow grows too fast.
// Here res runs down to -1 (the light's radius inside the edge) and maps to the visible
// fraction of a disc light (discVisible), so a penumbra straddles the edge, as an area light's
// does. Inside an occluder the ray marches on at the min step, and two measures say how far
// inside the edge it is: the depth h < 0 (the negative-distance march iq describes in his
// soft-shadow article), which is right for thick shapes but never reaches the light's radius in
// a thin plate, and shadowProbes across the ray where it entered the first surface it came
// within the hit epsilon of, which see how far the light's footprint reaches past the occluder.
float softShadowTwoSided(vec3 ro, vec3 rd, float mint, float maxt, float k) {
    vec3 qIn = vec3(0.0);  // where the ray entered the first surface it came near
    float tIn = -1.0;
    float res = 1.0;
    float ph = 0.0;
    float px = 0.0;  // the previous sample's step distance
    float s = 0.0;
    float t = mint;
    for (int i = 0; i < u_shadowSteps; i++) {
        vec3 q = ro + rd * t;
        vec2 hp = sceneShadowSDF(q, max(res, 0.0) * t / k);  // (step, penumbra distance)
        float h = hp.y;
        float y = h > 0.0 && s > 0.0 && s <= ph ? (h * h - ph * ph + s * s) / (2.0 * s) : 0.0;
        if (y <= 0.0 || y >= min(s, h)) y = 0.0;
        float d = h > 0.0 ? sqrt(h * h - y * y) : h;  // inside: the (negative) depth
        res = min(res, k * d / max(t - y, 1e-6));
        if (hp.x < u_shadowHitEps && tIn < 0.0) {
            // the surface between the previous sample and this one, where the two distances'
            // line crosses 0: this sample lies up to a min step inside, by the steps' phase,
            // and probes from it drew that phase as stripes across the shadow's edge
            float f = s > 0.0 && px > hp.x ? clamp(px / (px - hp.x), 0.0, 1.0) : 1.0;
            tIn = t - s * (1.0 - f);
            qIn = ro + rd * tIn;
        }
        if (res < -1.0) break;  // all of the light is hidden
        ph = h;
        px = hp.x;
        s = clamp(hp.x, u_shadowMinStep, shadowMaxStep(t));
        t += s;
        if (t > maxt) break;
    }
    // once per ray, after the march: probes inside the loop, one more loop level around
    // sceneSDF, came out wrong on llvmpipe for whole 8-pixel rows (the NumPy twin is right)
    if (tIn > 0.0) res = min(res, shadowProbes(qIn, rd, tIn / k));
    return discVisible(res);
}

// Hard shadow: the same march, but any hit is full shadow.
float hardShadow(vec3 ro, vec3 rd, float mint, float maxt) {
    float t = mint;
    for (int i = 0; i < u_shadowSteps; i++) {
        float h = sceneSDF(ro + rd * t).x;
        if (h < u_shadowHitEps) return 0.0;
        t += clamp(h, u_shadowMinStep, shadowMaxStep(t));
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

// Cone AO: the visible fraction of the hemisphere within u_aoRadius, cosine-weighted, estimated
// along u_aoDirections cones: the normal, then a ring 45 degrees off it. Along each cone the
// clearance d at u_aoSamples distances h, against the cone's radius h*tan(a) there, gives the
// part of the cone left open, 0.5 + 0.5*d/(h*tan(a)) (a half-plane through the disc), and the
// narrowest one is the cone's visibility. Every term is continuous in p: no hard bands where
// a sample of the chapter's AO crosses a surface, and an open plane gives exactly 1.
float ambientOcclusionCone(vec3 p, vec3 n) {
    // a tangent frame around n (the branchless orthonormal basis of Duff et al. 2017)
    float sgn = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (sgn + n.z);
    float b = n.x * n.y * a;
    vec3 t1 = vec3(1.0 + sgn * n.x * n.x * a, sgn * b, -sgn * n.x);
    vec3 t2 = vec3(b, sgn + n.y * n.y * a, -n.y);
    // the cones share the hemisphere's solid angle 2*pi, 2*pi*(1 - cos a) each, but are no
    // wider than tan(a) = cos(45 degrees), so that the ring's cones clear an open plane
    float cosA = max(1.0 - 1.0 / float(u_aoDirections), 0.5);
    float tanA = min(sqrt(1.0 - cosA * cosA) / cosA, 0.70710678);
    float ring = float(max(u_aoDirections - 1, 1));
    float vis = 0.0;
    float weight = 0.0;
    for (int j = ZERO; j < u_aoDirections; j++) {
        float phi = 6.2831853 * float(j - 1) / ring;
        vec3 dir = j == 0 ? n : normalize(n + cos(phi) * t1 + sin(phi) * t2);
        float open = 1.0;
        for (int i = 0; i < u_aoSamples; i++) {
            float h = u_aoRadius * float(i + 1) / float(u_aoSamples);
            float d = sceneSDF(p + dir * h).x;
            open = min(open, clamp(0.5 + 0.5 * d / (h * tanA), 0.0, 1.0));
        }
        float w = dot(dir, n);  // cosine weight
        vis += w * open;
        weight += w;
    }
    return vis / weight;
}

// Exponential fog: the fraction of the fog colour seen through `distance` of fog.
float fogAmount(float distance, float density) {
    return 1.0 - exp(-density * distance);
}
vec3 applyFog(vec3 color, vec3 fogColor, float distance, float density) {
    return mix(color, fogColor, fogAmount(distance, density));
}

// What a ray that hits nothing sees: the background, a backdrop beyond the fog (the fog lies on
// surfaces; scene.background None is the fog colour, so the two meet seamlessly).
vec3 skyColor() {
    return u_background;
}

// A surface fades into the sky over the last quarter of the way to the far plane, so the floor
// meets the sky in a soft straight line rather than a seam where the march stops.
vec3 fadeToSky(vec3 color, vec3 rd, float t) {
    return mix(color, skyColor(), smoothstep(0.75, 1.0, t / farDistance(rd)));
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

// The two-sided shadow's k for light i seen from `dist` away. A light with a radius casts the
// penumbra of its size: k = 1 / tan(its angular radius), which maps res = -1..1 onto the
// light's disc (a directional light's radius is that angle). Radius 0 keeps the light's k.
float lightK(int i, float dist) {
    float r = u_lightRadius[i];
    if (r <= 0.0) return u_lightK[i];
    if (u_lightPos[i].w > 0.5) return max(sqrt(max(dist * dist - r * r, 0.0)) / r, 1e-3);
    return 1.0 / tan(r);
}

bool insideLight(int i, float dist) {
    return u_lightPos[i].w > 0.5 && u_lightRadius[i] > 0.0 && dist <= u_lightRadius[i];
}

float shadowFactor(int i, vec3 p, vec3 n, vec4 light) {
    if (!featureOn(FEATURE_SHADOWS)) return 1.0;
    // start just off the surface: the hit point may lie up to u_hitEps inside it
    vec3 ro = p + n * (u_shadowOffset * u_hitEps);
    if (featureOn(FEATURE_HARD_SHADOWS)) return hardShadow(ro, light.xyz, u_shadowMint, light.w);
    if (featureOn(FEATURE_IMPROVED_SHADOWS) && featureOn(FEATURE_TWO_SIDED_SHADOWS)) {
        // inside a point light's ball the light is all round: no disc to cover
        if (insideLight(i, light.w)) return 1.0;
        return softShadowTwoSided(ro, light.xyz, u_shadowMint, light.w, lightK(i, light.w));
    }
    if (featureOn(FEATURE_IMPROVED_SHADOWS))
        return softShadowImproved(ro, light.xyz, u_shadowMint, light.w, u_lightK[i]);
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
    if (featureOn(FEATURE_AO))
        r.ao = featureOn(FEATURE_CONE_AO) ? ambientOcclusionCone(p, n) : ambientOcclusion(p, n);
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

// Tone mapping (shading.tone_map): 0 none (values above 1 clip), 1 Reinhard c/(1+c),
// 2 ACES filmic (Narkowicz's fit of the ACES reference curve), per channel.
vec3 toneMap(vec3 c) {
    if (u_toneMap == 1) return c / (1.0 + c);
    if (u_toneMap == 2) return clamp(c * (2.51 * c + 0.03) / (c * (2.43 * c + 0.59) + 0.14), 0.0, 1.0);
    return c;
}

// The exact sRGB transfer curve (IEC 61966-2-1), the inverse of how '#rrggbb' colours are read.
vec3 linearToSrgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    vec3 lo = c * 12.92;
    vec3 hi = 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055;
    return mix(lo, hi, step(vec3(0.0031308), c));
}

// Linear light to the display: tone map, then the sRGB curve, or the chapter's pow(1/gamma).
vec3 gammaCorrect(vec3 color) {
    color = toneMap(color);
    if (featureOn(FEATURE_SRGB)) return linearToSrgb(color);
    return pow(clamp(color, 0.0, 1.0), vec3(1.0 / u_gamma));
}
