// sdfray GLSL shading library -- signed distance primitives
//
// Formulas after Inigo Quilez, "distance functions" (iq, distfunctions:
// https://iquilezles.org/articles/distfunctions/), written out again for sdfray.
// Common subset of GLSL 4.30 and GLSL ES 3.00; concatenated after conventions.glsl.
// Every object is centred on the origin; every result is a lower bound of the true
// Euclidean distance, exact where the comment says so.
// NumPy twins: primitives.py beside this file (same names, same order; keep them in step).

// Sphere of radius r. Exact.
float sdSphere(vec3 p, float r)
{
    return length(p) - r;
}

// Axis-aligned box, b = half extents. Exact.
float sdBox(vec3 p, vec3 b)
{
    vec3 q = abs(p) - b;
    return length(max(q, 0.0)) + min(max(q.x, max(q.y, q.z)), 0.0);
}

// Box with rounded edges: b = half extents of the outer box (total extent stays b),
// r = corner radius (0 <= r <= min(b)). Exact.
float sdRoundBox(vec3 p, vec3 b, float r)
{
    vec3 q = abs(p) - b + r;
    return length(max(q, 0.0)) + min(max(q.x, max(q.y, q.z)), 0.0) - r;
}

// Plane dot(p, n) = offset, n = unit normal (points to the outside). Exact.
float sdPlane(vec3 p, vec3 n, float offset)
{
    return dot(p, n) - offset;
}

// Torus in the xz plane: t.x = major (ring) radius, t.y = minor (tube) radius. Exact.
float sdTorus(vec3 p, vec2 t)
{
    vec2 q = vec2(length(p.xz) - t.x, p.y);
    return length(q) - t.y;
}

// Capsule: segment from a to b, radius r. Exact (a == b gives a sphere).
float sdCapsule(vec3 p, vec3 a, vec3 b, float r)
{
    vec3 pa = p - a;
    vec3 ba = b - a;
    float h = clamp(dot(pa, ba) / max(dot(ba, ba), 1e-12), 0.0, 1.0);
    return length(pa - ba * h) - r;
}

// Cylinder with flat caps, axis y: h = half height, r = radius. Exact.
float sdCappedCylinder(vec3 p, float h, float r)
{
    vec2 d = abs(vec2(length(p.xz), p.y)) - vec2(r, h);
    return min(max(d.x, d.y), 0.0) + length(max(d, 0.0));
}

// Cone frustum, axis y: h = half height, r1 = radius at y = -h, r2 = radius at y = +h. Exact.
float sdCappedCone(vec3 p, float h, float r1, float r2)
{
    vec2 q = vec2(length(p.xz), p.y);
    vec2 k1 = vec2(r2, h);
    vec2 k2 = vec2(r2 - r1, 2.0 * h);
    vec2 ca = vec2(q.x - min(q.x, (q.y < 0.0) ? r1 : r2), abs(q.y) - h);
    vec2 cb = q - k1 + k2 * clamp(dot(k1 - q, k2) / dot(k2, k2), 0.0, 1.0);
    float s = (cb.x < 0.0 && ca.y < 0.0) ? -1.0 : 1.0;
    return s * sqrt(min(dot(ca, ca), dot(cb, cb)));
}

// Axis-aligned ellipsoid, r = semi-axes. A bound: (length(p/r) - 1) * min(r), which never
// overestimates (iq's faster k0*(k0-1)/k1 form can overestimate, so it is not used); exact
// only for a sphere.
float sdEllipsoid(vec3 p, vec3 r)
{
    float k = length(p / r);
    return (k - 1.0) * min(min(r.x, r.y), r.z);
}

// Regular octahedron |x| + |y| + |z| = s (s = centre-to-vertex distance). Exact.
float sdOctahedron(vec3 p, float s)
{
    p = abs(p);
    float m = p.x + p.y + p.z - s;
    vec3 q;
    if (3.0 * p.x < m) {
        q = p.xyz;
    } else if (3.0 * p.y < m) {
        q = p.yzx;
    } else if (3.0 * p.z < m) {
        q = p.zxy;
    } else {
        return m * 0.57735027;
    }
    float k = clamp(0.5 * (q.z - q.y + s), 0.0, s);
    return length(vec3(q.x, q.y - s + k, q.z - k));
}

// Hexagonal prism, axis z: h.x = apothem (centre to flat side, flat sides facing +-y),
// h.y = half length. Exact.
float sdHexPrism(vec3 p, vec2 h)
{
    const vec3 k = vec3(-0.8660254, 0.5, 0.57735027);
    p = abs(p);
    p.xy -= 2.0 * min(dot(k.xy, p.xy), 0.0) * k.xy;
    vec2 d = vec2(length(p.xy - vec2(clamp(p.x, -k.z * h.x, k.z * h.x), h.x)) * sign(p.y - h.x),
                  p.z - h.y);
    return min(max(d.x, d.y), 0.0) + length(max(d, 0.0));
}

// Triangular prism, axis z: equilateral triangle with inradius h.x * 0.5 (apex on +y),
// h.y = half length. A bound (max of the face planes).
float sdTriPrism(vec3 p, vec2 h)
{
    vec3 q = abs(p);
    return max(q.z - h.y, max(q.x * 0.8660254 + p.y * 0.5, -p.y) - h.x * 0.5);
}

// Chain link in the xy plane: le = half length of the straight parts (along y),
// r1 = radius of the centre line, r2 = tube radius. Exact.
float sdLink(vec3 p, float le, float r1, float r2)
{
    vec3 q = vec3(p.x, max(abs(p.y) - le, 0.0), p.z);
    return length(vec2(length(q.xy) - r1, q.z)) - r2;
}

// Torus arc in the xy plane, symmetric about +y: sc = (sin, cos) of the half opening angle,
// ra = major radius, rb = tube radius. Exact. iq's sqrt(dot(p,p) + ra*ra - 2.0*ra*k) written as
// the two lengths it equals (beyond the opening angle: distance to the arc's end point), which
// keeps float precision near the tube's centre line.
float sdCappedTorus(vec3 p, vec2 sc, float ra, float rb)
{
    p.x = abs(p.x);
    float k = (sc.y * p.x > sc.x * p.y) ? length(p - vec3(ra * sc, 0.0))
                                        : length(vec2(length(p.xy) - ra, p.z));
    return k - rb;
}

// Edges of a box: b = half extents (outer), e = half thickness of the bars (they are 2e
// wide, flush with the outer box). Exact.
float sdBoxFrame(vec3 p, vec3 b, float e)
{
    p = abs(p) - b;
    vec3 q = abs(p + e) - e;
    return min(min(length(max(vec3(p.x, q.y, q.z), 0.0)) + min(max(p.x, max(q.y, q.z)), 0.0),
                   length(max(vec3(q.x, p.y, q.z), 0.0)) + min(max(q.x, max(p.y, q.z)), 0.0)),
               length(max(vec3(q.x, q.y, p.z), 0.0)) + min(max(q.x, max(q.y, p.z)), 0.0));
}

// Square pyramid: unit square base on y = 0 centred on the origin, apex at (0, h, 0). Exact.
// iq's formula measures only the four side triangles, which overestimates below the base and
// inside near it; sdfray adds the base square (the early return and the max with -p.y).
float sdPyramid(vec3 p, float h)
{
    if (p.y <= 0.0) {
        return length(max(abs(p) - vec3(0.5, 0.0, 0.5), 0.0));
    }
    float m2 = h * h + 0.25;
    p.xz = abs(p.xz);
    p.xz = (p.z > p.x) ? p.zx : p.xz;
    p.xz -= 0.5;
    vec3 q = vec3(p.z, h * p.y - 0.5 * p.x, h * p.x + 0.5 * p.y);
    float s = max(-q.x, 0.0);
    float t = clamp((q.y - 0.5 * p.z) / (m2 + 0.25), 0.0, 1.0);
    float a = m2 * (q.x + s) * (q.x + s) + q.y * q.y;
    float b = m2 * (q.x + 0.5 * t) * (q.x + 0.5 * t) + (q.y - m2 * t) * (q.y - m2 * t);
    float d2 = (min(q.y, -q.x * m2 - q.y * 0.5) > 0.0) ? 0.0 : min(a, b);
    float d = sqrt((d2 + q.z * q.z) / m2) * sign(max(q.z, -p.y));
    return max(d, -p.y);
}
