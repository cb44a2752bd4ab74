// Anti-aliasing: n x n samples per pixel (shading.aa, the uniform u_aa), averaged after the
// output curve. With aa_edges on, a pixel is first probed by four sample rays (marched, not
// shaded); only where they disagree (a hit and a miss, another material, or a hit off the
// plane of the first) are all n x n samples shaded, else one centre sample stands for the
// pixel. Every sample of a pixel starts marching where the pixel's cone touched a surface, so
// the probes and samples share the long way from the camera.

// Sample (i, j) of n x n, as an offset from the pixel centre in pixels: an n-rooks pattern on a
// rotated grid (each row and column of the n x n sub-grid holds one sample per sub-cell);
// n = 2 gives the classic rotated grid (-3/8, -1/8), (1/8, -3/8), (-1/8, 3/8), (3/8, 1/8).
vec2 aaOffset(int i, int j, int n) {
    float fn = float(n);
    return vec2((float(i) + (float(j) + 0.5) / fn) / fn - 0.5,
                (float(j) + (float(n - 1 - i) + 0.5) / fn) / fn - 0.5);
}

// Sphere tracing of the pixel's cone (radius 0.75 pixel, more than any sample's offset): the
// t where a surface first comes within two cone radii. Every sample ray of the pixel is clear
// of surfaces up to there (each stays within one cone radius of the centre ray).
float pixelCone(vec3 rd) {
    float r = 0.75 * pixelAngle();
    float tmax = farDistance(rd);
    float t = 0.0;
    for (int i = 0; i < u_maxSteps; i++) {
        float h = sceneSDF(u_camPos + rd * t).x;
        if (h < 2.0 * r * t + u_hitEps) break;
        t += h - r * t;
        if (t > tmax) break;
    }
    return min(t, tmax);
}

// Whether the four probes (the n = 2 pattern) see an edge: a hit and a miss, two materials, a
// hit farther than a quarter of the pixel's footprint from the plane of the first hit, or the
// normals of the first and last probe more than 5 degrees apart (a rounded edge seen at a
// grazing angle, where a highlight is a line one pixel wide). One getNormal call site, so the
// compiler inlines the scene's normals once here.
bool pixelHasEdge(vec2 fragCoord, float coneT) {
    marchStart = coneT;
    bool anyHit = false;
    bool anyMiss = false;
    vec3 p0 = vec3(0.0);
    vec3 n0 = vec3(0.0);
    float id0 = -1.0;
    float tol = 0.0;
    bool edge = false;
    for (int k = 0; k < 4; k++) {
        vec3 rd = cameraRay(fragCoord + aaOffset(k % 2, k / 2, 2));
        float t = march(u_camPos, rd).x;
        if (t < 0.0) {
            anyMiss = true;
            continue;
        }
        anyHit = true;
        vec3 p = u_camPos + rd * t;
        float id = sceneSDF(p).y;
        bool first = id0 < 0.0;
        if (!first && (id != id0 || abs(dot(p - p0, n0)) > tol)) edge = true;
        if (first || k == 3) {
            vec3 n = getNormal(p);
            if (first) {
                p0 = p;
                n0 = n;
                id0 = id;
                tol = 0.25 * t * pixelAngle();
            } else if (dot(n, n0) < 0.9962) {
                edge = true;
            }
        }
    }
    marchStart = 0.0;
    return edge || (anyHit && anyMiss);
}

// How many samples per side a pixel takes (u_aa in the beauty view, 1 in the others: they
// read back as the number at the pixel's centre), and for n > 1 where its samples start
// marching (coneT) and whether all n x n are shaded (refine) or one centre sample stands in.
int aaSide() {
    return u_view == VIEW_BEAUTY ? u_aa : 1;
}
bool aaRefine(vec2 fragCoord, int n, out float coneT) {
    coneT = 0.0;
    if (n == 1) return false;
    coneT = pixelCone(cameraRay(fragCoord));
    return !featureOn(FEATURE_AA_EDGES) || pixelHasEdge(fragCoord, coneT);
}

// Samples k0 .. k1 - 1 of the pixel added to color: one call of renderPixel in one loop, so
// the compiler inlines the scene's shading once.
vec3 aaSamples(vec2 fragCoord, int n, bool refine, float coneT, int k0, int k1, vec3 color) {
    marchStart = coneT;
    for (int k = k0; k < k1; k++) {
        vec2 offset = refine ? aaOffset(k % n, k / n, n) : vec2(0.0);
        color += renderPixel(fragCoord + offset);
    }
    marchStart = 0.0;
    return color;
}

// The outlier pass (outliers.glsl) runs where anti-aliasing does, with aa_outliers on.
bool aaOutlierPass() {
    return aaSide() > 1 && featureOn(FEATURE_AA_OUTLIERS);
}

// The pixel's colour: renderPixel at the centre (aa 1), else the mean of its n x n samples, or
// one centre sample where aa_edges finds no edge; an outlier's (outliers.glsl) the mean of
// u_aaOutlierSide x u_aaOutlierSide samples. main_compute.glsl takes the same steps, there
// possibly one dispatch at a time.
vec3 renderAA(vec2 fragCoord, bool outlier) {
    int n = aaSide();
    float coneT;
    bool refine = aaRefine(fragCoord, n, coneT);
    if (outlier) {
        n = u_aaOutlierSide;
        refine = true;
    }
    int count = refine ? n * n : 1;
    return aaSamples(fragCoord, n, refine, coneT, 0, count, vec3(0.0)) / float(count);
}
