// Operators. Combinations take and return vec2(distance, material id); the Surface variants
// (used once per pixel by sceneMaterial) carry the blended material instead of an id.
// Domain operators map the point before the child is evaluated; *Bound functions correct the
// child's distance afterwards so the result stays a lower bound.

// ---- combinations: hard -------------------------------------------------------------
vec2 opUnion(vec2 a, vec2 b) { return a.x < b.x ? a : b; }
vec2 opIntersection(vec2 a, vec2 b) { return a.x > b.x ? a : b; }
// a minus b; the result keeps a's material
vec2 opDifference(vec2 a, vec2 b) { return vec2(max(a.x, -b.x), a.y); }

// ---- combinations: smooth (polynomial smooth min, iq) -------------------------------
// h is the weight of a; the material of the side with more weight wins
float smoothUnionWeight(float a, float b, float k) { return clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0); }
float smoothIntersectionWeight(float a, float b, float k) { return clamp(0.5 - 0.5 * (b - a) / k, 0.0, 1.0); }
float smoothDifferenceWeight(float a, float b, float k) { return clamp(0.5 - 0.5 * (b + a) / k, 0.0, 1.0); }

vec2 opSmoothUnion(vec2 a, vec2 b, float k) {
    float h = smoothUnionWeight(a.x, b.x, k);
    return vec2(mix(b.x, a.x, h) - k * h * (1.0 - h), h > 0.5 ? a.y : b.y);
}
vec2 opSmoothIntersection(vec2 a, vec2 b, float k) {
    float h = smoothIntersectionWeight(a.x, b.x, k);
    return vec2(mix(b.x, a.x, h) + k * h * (1.0 - h), h > 0.5 ? a.y : b.y);
}
vec2 opSmoothDifference(vec2 a, vec2 b, float k) {
    float h = smoothDifferenceWeight(a.x, b.x, k);
    return vec2(mix(a.x, -b.x, h) + k * h * (1.0 - h), a.y);
}

// ---- the same combinations on Surfaces (distance + material) -------------------------
struct Surface {
    float d;
    vec3 color;
    float shininess;
    float specular;
    float id;
};

Surface mixSurface(Surface b, Surface a, float h, float d) {
    // h = weight of a, as GLSL mix(b, a, h)
    return Surface(d, mix(b.color, a.color, h), mix(b.shininess, a.shininess, h),
                   mix(b.specular, a.specular, h), h > 0.5 ? a.id : b.id);
}
// (if, not ?:, on structs: GLSL ES 3.00 as WebGL2 runs it forbids ?: on structures)
Surface surfUnion(Surface a, Surface b) { if (a.d < b.d) return a; return b; }
Surface surfIntersection(Surface a, Surface b) { if (a.d > b.d) return a; return b; }
Surface surfDifference(Surface a, Surface b) { a.d = max(a.d, -b.d); return a; }
Surface surfSmoothUnion(Surface a, Surface b, float k) {
    float h = smoothUnionWeight(a.d, b.d, k);
    return mixSurface(b, a, h, mix(b.d, a.d, h) - k * h * (1.0 - h));
}
Surface surfSmoothIntersection(Surface a, Surface b, float k) {
    float h = smoothIntersectionWeight(a.d, b.d, k);
    return mixSurface(b, a, h, mix(b.d, a.d, h) + k * h * (1.0 - h));
}
Surface surfSmoothDifference(Surface a, Surface b, float k) {
    float h = smoothDifferenceWeight(a.d, b.d, k);
    a.d = mix(a.d, -b.d, h) + k * h * (1.0 - h);
    return a;
}

// ---- transforms (the point moves by the inverse transform) ---------------------------
vec3 opTranslate(vec3 p, vec3 t) { return p - t; }
// rotation of the object by angle (radians) about a unit axis (Rodrigues), applied inversely
vec3 opRotateAxis(vec3 p, vec3 axis, float angle) {
    float c = cos(angle);
    float s = sin(angle);
    // inverse rotation = rotation by -angle
    return p * c - cross(axis, p) * s + axis * dot(axis, p) * (1.0 - c);
}
vec3 opScale(vec3 p, float s) { return p / s; }
float opScaleBound(float d, float s) { return d * s; }

// ---- domain operators ------------------------------------------------------------------
// s = cell size per axis; 0 leaves that axis alone. floor(x + 0.5) rather than round() so
// every backend breaks ties the same way.
vec3 opRepeat(vec3 p, vec3 s) {
    vec3 safe = max(s, vec3(1e-6));
    vec3 q = p - s * floor(p / safe + 0.5);
    return mix(p, q, step(vec3(1e-6), s));
}
// c = instances on each side of the origin per axis (2c + 1 in all)
vec3 opRepeatLimited(vec3 p, vec3 s, vec3 c) {
    vec3 safe = max(s, vec3(1e-6));
    vec3 q = p - s * clamp(floor(p / safe + 0.5), -c, c);
    return mix(p, q, step(vec3(1e-6), s));
}
// mask = 1 on each mirrored axis
vec3 opMirror(vec3 p, vec3 mask) { return mix(p, abs(p), mask); }
// twist about the y axis by k radians per unit of height
vec3 opTwist(vec3 p, float k) {
    float c = cos(k * p.y);
    float s = sin(k * p.y);
    return vec3(c * p.x - s * p.z, p.y, s * p.x + c * p.z);
}
// The twist stretches space by at most 1 + |k| * r at radius r from the axis; dividing by the
// stretch at the farthest radius the true surface can be at keeps a lower bound.
float opTwistBound(float d, vec3 p, float k) {
    return d / (1.0 + abs(k) * (length(p.xz) + abs(d)));
}
// bend in the xy plane by k radians per unit along x
vec3 opBend(vec3 p, float k) {
    float c = cos(k * p.x);
    float s = sin(k * p.x);
    return vec3(c * p.x - s * p.y, s * p.x + c * p.y, p.z);
}
float opBendBound(float d, vec3 p, float k) {
    return d / (1.0 + abs(k) * (length(p.xy) + abs(d)));
}
// stretch the child by h on each axis (exact outside)
vec3 opElongate(vec3 p, vec3 h) { return p - clamp(p, -h, h); }
float opRound(float d, float r) { return d - r; }
// a skin `thickness` thick, half of it each side of the child's surface
float opShell(float d, float thickness) { return abs(d) - 0.5 * thickness; }
