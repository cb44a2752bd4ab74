// sdfray GLSL shading library -- 2D shapes, and the solids made of them
//
// A 2D shape is a signed distance in the plane: float sdXxx(vec2 p, ...), centred on the
// origin, sizes as full extents like the solids. Exact where the comment says so, a lower bound
// everywhere. op2Xxx combine and move 2D shapes (their float distances; opRound, opShell and
// opScaleBound of operators.glsl serve them as they are). A solid is made of a profile by a
// point map (vec3 -> vec2: opSliceXY, opTwistXY, opRevolve) and a leaf that turns the
// profile's distance into the solid's (sdExtrude, sdTwistedExtrude, sdExtrudeTo, sdRevolved).
// Common subset of GLSL 4.30 and GLSL ES 3.00; concatenated after operators.glsl.
// NumPy twins: shapes2d.py beside this file (same names; keep them in step).

// ---- 2D shapes ------------------------------------------------------------------------

// Circle of radius r. Exact.
float sdCircle(vec2 p, float r)
{
    return length(p) - r;
}

// Axis-aligned rectangle, b = half extents. Exact.
float sdRectangle(vec2 p, vec2 b)
{
    vec2 d = abs(p) - b;
    return length(max(d, 0.0)) + min(max(d.x, d.y), 0.0);
}

// Rectangle with round corners: b = half extents of the whole, r = corner radius
// (0 <= r <= min(b)). Exact.
float sdRoundedRectangle(vec2 p, vec2 b, float r)
{
    vec2 q = abs(p) - b + r;
    return length(max(q, 0.0)) + min(max(q.x, q.y), 0.0) - r;
}

// Regular polygon: r = centre to each vertex, an = pi / (number of sides); one side faces -y
// (the shape stands on it). The plane is folded into the wedge of the side below the centre:
// q.x runs along the apothem, q.y across it. Exact.
float sdRegularPolygon(vec2 p, float r, float an)
{
    float a = atan(p.x, -p.y);
    float w = a - 2.0 * an * floor((a + an) / (2.0 * an));
    vec2 q = length(p) * vec2(cos(w), abs(sin(w)));
    vec2 e = vec2(r * cos(an), r * sin(an));
    return length(q - vec2(e.x, clamp(q.y, 0.0, e.y))) * sign(q.x - e.x);
}

// One edge a -> b of a polygon: acc.x = the least squared distance to the edges so far,
// acc.y = the sign so far (-1 after an odd number of edges cross the ray from p toward +x).
// A polygon of n vertices is n of these steps, then polygonDistance.
vec2 polygonEdge(vec2 p, vec2 acc, vec2 a, vec2 b)
{
    vec2 e = b - a;
    vec2 w = p - a;
    vec2 q = w - e * clamp(dot(w, e) / dot(e, e), 0.0, 1.0);
    float s = acc.y;
    float c = e.x * w.y - e.y * w.x;
    bool up = a.y <= p.y && p.y < b.y;
    bool down = b.y <= p.y && p.y < a.y;
    if ((up && c > 0.0) || (down && c < 0.0)) s = -s;
    return vec2(min(acc.x, dot(q, q)), s);
}

// The signed distance of a polygon from its last polygonEdge. Exact (any simple polygon).
float polygonDistance(vec2 acc)
{
    return acc.y * sqrt(acc.x);
}

// Segment from a to b as a stroke of half width r (round ends). Exact.
float sdSegment(vec2 p, vec2 a, vec2 b, float r)
{
    vec2 pa = p - a;
    vec2 ba = b - a;
    float h = clamp(dot(pa, ba) / max(dot(ba, ba), 1e-12), 0.0, 1.0);
    return length(pa - ba * h) - r;
}

// Arc of a circle, symmetric about +y: sc = (sin, cos) of the half opening angle, ra = radius,
// rb = half width of the stroke (round ends). Exact.
float sdArc(vec2 p, vec2 sc, float ra, float rb)
{
    p.x = abs(p.x);
    float k = (sc.y * p.x > sc.x * p.y) ? length(p - sc * ra) : abs(length(p) - ra);
    return k - rb;
}

// Axis-aligned ellipse, r = semi-axes. A bound: (length(p/r) - 1) * min(r), 1-Lipschitz and
// zero on the curve; exact only for a circle.
float sdEllipse(vec2 p, vec2 r)
{
    return (length(p / r) - 1.0) * min(r.x, r.y);
}

// ---- 2D combinations (of distances) ---------------------------------------------------
float op2Union(float a, float b) { return min(a, b); }
float op2Intersection(float a, float b) { return max(a, b); }
float op2Difference(float a, float b) { return max(a, -b); }
float op2SmoothUnion(float a, float b, float k) {
    float h = smoothUnionWeight(a, b, k);
    return mix(b, a, h) - k * h * (1.0 - h);
}
float op2SmoothIntersection(float a, float b, float k) {
    float h = smoothIntersectionWeight(a, b, k);
    return mix(b, a, h) + k * h * (1.0 - h);
}
float op2SmoothDifference(float a, float b, float k) {
    float h = smoothDifferenceWeight(a, b, k);
    return mix(a, -b, h) + k * h * (1.0 - h);
}

// ---- 2D transforms (the point moves by the inverse transform) -------------------------
vec2 op2Translate(vec2 p, vec2 t) { return p - t; }
// rotation of the shape by angle (radians, counter-clockwise), applied inversely
vec2 op2Rotate(vec2 p, float angle) {
    float c = cos(angle);
    float s = sin(angle);
    return vec2(c * p.x + s * p.y, c * p.y - s * p.x);
}
vec2 op2Scale(vec2 p, float s) { return p / s; }

// ---- solids from profiles ---------------------------------------------------------------
// the profile's plane for an extrusion along z
vec2 opSliceXY(vec3 p) { return p.xy; }
// ... turned by k radians per unit of z (a twisted extrusion)
vec2 opTwistXY(vec3 p, float k) {
    float c = cos(k * p.z);
    float s = sin(k * p.z);
    return vec2(c * p.x + s * p.y, c * p.y - s * p.x);
}
// the profile's plane for a revolution about the y axis: its x axis at distance offset
vec2 opRevolve(vec3 p, float offset) { return vec2(length(p.xz) - offset, p.y); }

// Extrusion along z of a profile whose distance at p.xy is d: h = half height. Exact where
// the profile's distance is.
float sdExtrude(vec3 p, float d, float h)
{
    vec2 w = vec2(d, abs(p.z) - h);
    return min(max(w.x, w.y), 0.0) + length(max(w, 0.0));
}

// The distance to the cylinder about z of radius r that holds a profile, extruded: a lower
// bound of the solid's distance that is close far away (r = 1e30: none known).
float outerCylinder(vec3 p, float r, float h)
{
    return sdExtrude(p, length(p.xy) - r, h);
}

// A twisted extrusion: d = the profile's distance at opTwistXY(p, k), r = a radius holding the
// profile. The twist stretches space by at most 1 + |k| s at radius s from the z axis; dividing
// by the stretch at the farthest radius within reach keeps a lower bound (as opTwistBound does
// about y), and so does the cylinder holding the solid: the larger of the two is used.
float sdTwistedExtrude(vec3 p, float d, float h, float k, float r)
{
    float e = sdExtrude(p, d, h);
    return max(e / (1.0 + abs(k) * (length(p.xy) + abs(e))), outerCylinder(p, r, h));
}

// The shape at z = -h whose distance is a, morphing into the one at z = +h whose distance is b
// (h = half height); ease = 0: linear, 1: smoothstep. The blend's slope along z is at most
// g = slope * |b - a| / (2h) (slope 1 linear, 1.5 smoothstep), and |b - a| grows by at most 2
// per unit moved; the extrusion then stretches space by at most 1 + g, so dividing by that
// bound within reach keeps a lower bound, as does the cylinder of radius r holding both profiles.
float sdExtrudeTo(vec3 p, float a, float b, float h, float ease, float r)
{
    float t = clamp(0.5 + 0.5 * p.z / h, 0.0, 1.0);
    float f = mix(t, t * t * (3.0 - 2.0 * t), ease);
    float e = sdExtrude(p, mix(a, b, f), h);
    float slope = (1.0 + 0.5 * ease) / (2.0 * h);
    float g = slope * (abs(b - a) + 2.0 * abs(e));
    return max(e / (1.0 + g), outerCylinder(p, r, h));
}

// A solid of revolution: d = the profile's distance at opRevolve(p, offset). Exact where the
// profile's distance is and the profile lies at x >= -offset.
float sdRevolved(vec3 p, float d)
{
    return d;
}
