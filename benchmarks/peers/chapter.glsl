// The chapter scene, hand-written straight from the chapter's code: what a graphics programmer
// would write without sdfray. Ground plane, unit sphere, box, small sphere, one point light,
// all six techniques. Constants are literals; only the resolution is a uniform.
// Compiled as a compute shader (#define COMPUTE) or as a fragment shader.
uniform vec2 iResolution;

const vec3 camPos = vec3(0.0, 1.5, 6.0);
const vec3 camTarget = vec3(0.0, 0.0, 0.0);
const float fov = 45.0;
const vec3 lightPos = vec3(4.0, 5.0, 3.0);
const vec3 lightColor = vec3(1.0);
const float shadowK = 8.0;
const vec3 ambient = vec3(0.15);
const float fogDensity = 0.05;
const vec3 fogColor = vec3(0.6, 0.7, 0.8);
const float shininess = 32.0;
const float specularStrength = 0.5;

float sdSphere(vec3 p, float r) { return length(p) - r; }
float sdBox(vec3 p, vec3 b) {
    vec3 q = abs(p) - b;
    return length(max(q, 0.0)) + min(max(q.x, max(q.y, q.z)), 0.0);
}

// distance and object id
vec2 sceneSDFId(vec3 p) {
    vec2 r = vec2(p.y + 1.0, 0.0);                                   // ground plane y = -1
    float d = sdSphere(p, 1.0);                                      // unit sphere
    if (d < r.x) r = vec2(d, 1.0);
    d = sdBox(p - vec3(-2.2, -0.4, 0.3), vec3(0.6));                 // box
    if (d < r.x) r = vec2(d, 2.0);
    d = sdSphere(p - vec3(1.7, -0.6, 0.9), 0.4);                     // small sphere
    if (d < r.x) r = vec2(d, 3.0);
    return r;
}
float sceneSDF(vec3 p) { return sceneSDFId(p).x; }

vec3 albedo(float id) {
    if (id < 0.5) return vec3(0.7);
    if (id < 1.5) return vec3(0.8, 0.3, 0.2);
    if (id < 2.5) return vec3(0.2, 0.5, 0.8);
    return vec3(0.9, 0.8, 0.3);
}

vec3 getNormal(vec3 p) {
    float eps = 0.001;
    return normalize(vec3(
        sceneSDF(p + vec3(eps, 0, 0)) - sceneSDF(p - vec3(eps, 0, 0)),
        sceneSDF(p + vec3(0, eps, 0)) - sceneSDF(p - vec3(0, eps, 0)),
        sceneSDF(p + vec3(0, 0, eps)) - sceneSDF(p - vec3(0, 0, eps))
    ));
}

float softShadow(vec3 ro, vec3 rd, float mint, float maxt, float k) {
    float res = 1.0;
    float t = mint;
    for (int i = 0; i < 64; i++) {
        float h = sceneSDF(ro + rd * t);
        res = min(res, k * h / t);
        t += clamp(h, 0.02, 0.1);
        if (h < 0.001 || t > maxt) break;
    }
    return clamp(res, 0.0, 1.0);
}

float ambientOcclusion(vec3 p, vec3 n) {
    float occ = 0.0;
    float scale = 1.0;
    for (int i = 0; i < 5; i++) {
        float h = 0.01 + 0.12 * float(i);
        float d = sceneSDF(p + n * h);
        occ += (h - d) * scale;
        scale *= 0.95;
    }
    return clamp(1.0 - 3.0 * occ, 0.0, 1.0);
}

vec3 render(vec2 fragCoord) {
    vec3 forward = normalize(camTarget - camPos);
    vec3 right = normalize(cross(forward, vec3(0.0, 1.0, 0.0)));
    vec3 up = cross(right, forward);
    vec2 uv = (2.0 * fragCoord - iResolution) / iResolution.y;
    vec3 rd = normalize(uv.x * right + uv.y * up + forward / tan(radians(fov) * 0.5));
    float t = 0.0;
    bool hit = false;
    for (int i = 0; i < 256; i++) {
        float h = sceneSDF(camPos + rd * t);
        if (h < 0.001) { hit = true; break; }
        t += h;
        if (t > 100.0) break;
    }
    if (!hit) return pow(fogColor, vec3(1.0 / 2.2));   // the sky: fog colour at any distance
    vec3 p = camPos + rd * t;
    vec3 normal = getNormal(p);
    vec3 surfaceColor = albedo(sceneSDFId(p).y);

    vec3 toLight = lightPos - p;
    float lightDist = length(toLight);
    vec3 lightDir = toLight / lightDist;
    float diffuse = max(dot(normal, lightDir), 0.0);
    vec3 viewDir = normalize(camPos - p);
    vec3 halfDir = normalize(lightDir + viewDir);
    float specular = pow(max(dot(normal, halfDir), 0.0), shininess);
    float shadow = softShadow(p + normal * 0.002, lightDir, 0.02, lightDist, shadowK);
    float ao = ambientOcclusion(p, normal);

    vec3 color = surfaceColor * ambient * ao
               + lightColor * shadow * (surfaceColor * diffuse + specularStrength * specular);
    float fogAmount = 1.0 - exp(-fogDensity * t);
    vec3 finalColor = mix(color, fogColor, fogAmount);
    return pow(clamp(finalColor, 0.0, 1.0), vec3(1.0 / 2.2));
}

#ifdef COMPUTE
layout(local_size_x = 8, local_size_y = 8) in;
layout(rgba8, binding = 0) writeonly uniform highp image2D outImage;
void main() {
    ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
    if (pixel.x >= int(iResolution.x) || pixel.y >= int(iResolution.y)) return;
    // row 0 = top, as sdfray stores images
    vec2 fragCoord = vec2(float(pixel.x) + 0.5, iResolution.y - float(pixel.y) - 0.5);
    imageStore(outImage, pixel, vec4(render(fragCoord), 1.0));
}
#else
out vec4 fragColor;
void main() { fragColor = vec4(render(gl_FragCoord.xy), 1.0); }
#endif
