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
// wide, flush with the outer box). Exact outside; inside, where the bars meet at a corner, a
// bound (the nearest of three boxes' depths, less than the true depth).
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

// Capsule along y: h = half of its full height (round ends included), r = radius. Exact.
float sdVerticalCapsule(vec3 p, float h, float r)
{
    float c = max(h - r, 0.0);
    p.y -= clamp(p.y, -c, c);
    return length(p) - r;
}

// Cylinder with rounded rims, axis y: r = radius, h = half height (both of the whole),
// rb = radius of the rounding. The rounding of a smaller cylinder by rb. Exact.
float sdRoundedCylinder(vec3 p, float r, float h, float rb)
{
    vec2 d = vec2(length(p.xz) - r + rb, abs(p.y) - h + rb);
    return min(max(d.x, d.y), 0.0) + length(max(d, 0.0)) - rb;
}

// Cone frustum from point a (radius ra) to point b (radius rb). Exact: the point is carried
// into the segment's frame (x = distance from the axis, y = along it from its middle) and
// measured by sdCappedCone.
float sdCappedConeAB(vec3 p, vec3 a, vec3 b, float ra, float rb)
{
    vec3 ba = b - a;
    vec3 pa = p - a;
    float l = length(ba);
    float t = dot(pa, ba) / dot(ba, ba);
    float x = length(pa - ba * t);
    return sdCappedCone(vec3(x, (t - 0.5) * l, 0.0), 0.5 * l, ra, rb);
}

// Round cone, axis y: a ball of radius r1 at y = -h/2, one of radius r2 at y = +h/2, and the
// cone tangent to both. The side line's normal is (a, b), b = (r1 - r2) / h; k runs along the
// side from the lower ball's tangent point (0) to the upper one's (a * h). Exact (h > |r1 - r2|).
float sdRoundCone(vec3 p, float r1, float r2, float h)
{
    vec2 q = vec2(length(p.xz), p.y + 0.5 * h);
    float b = (r1 - r2) / h;
    float a = sqrt(1.0 - b * b);
    float k = dot(q, vec2(-b, a));
    if (k < 0.0) return length(q) - r1;
    if (k > a * h) return length(q - vec2(0.0, h)) - r2;
    return dot(q, vec2(a, b)) - r1;
}

// Solid angle: the part of a ball of radius ra within the cone of half angle with
// sc = (sin, cos) about +y, apex at the origin (a spherical sector). Exact.
float sdSolidAngle(vec3 p, vec2 sc, float ra)
{
    vec2 q = vec2(length(p.xz), p.y);
    float l = length(q) - ra;
    float m = length(q - sc * clamp(dot(q, sc), 0.0, ra));
    return max(l, m * sign(sc.y * q.x - sc.x * q.y));
}

// Rhombus slab: half diagonals la (along x) and lb (along z) of the whole, half height h
// (along y), edges rounded by ra. The rounding of a rhombus smaller by ra, extruded. Exact.
float sdRhombus(vec3 p, float la, float lb, float h, float ra)
{
    p = abs(p);
    vec2 a = vec2(la - ra, 0.0);
    vec2 e = vec2(ra - la, lb - ra);
    vec2 w = p.xz - a;
    float s = sign(p.x * e.y + p.z * a.x - a.x * e.y);
    float d = length(w - e * clamp(dot(w, e) / dot(e, e), 0.0, 1.0)) * s - ra;
    vec2 q = vec2(d, p.y - h);
    return min(max(q.x, q.y), 0.0) + length(max(q, 0.0));
}

// Cut sphere: the part of a ball of radius r above the plane y = h (|h| < r). Its profile's
// edge is an arc (directions above the rim (w, h)) and a flat disc; the distance is the
// nearer of the two, negative inside. Exact.
float sdCutSphere(vec3 p, float r, float h)
{
    float w = sqrt(r * r - h * h);
    vec2 q = vec2(length(p.xz), p.y);
    float arc = (w * q.y - h * q.x >= 0.0) ? abs(length(q) - r) : length(q - vec2(w, h));
    float disc = length(vec2(max(q.x - w, 0.0), q.y - h));
    float d = min(arc, disc);
    return (length(q) < r && q.y > h) ? -d : d;
}

// Bowl: the part of a sphere of radius r below the plane y = h (|h| < r), as a skin t thick
// on each side of it (2t in all). Exact.
float sdCutHollowSphere(vec3 p, float r, float h, float t)
{
    float w = sqrt(r * r - h * h);
    vec2 q = vec2(length(p.xz), p.y);
    return ((h * q.x < w * q.y) ? length(q - vec2(w, h)) : abs(length(q) - r)) - t;
}

// Death star: a ball of radius ra with a ball of radius rb, centred at (d, 0, 0), carved out
// of it (|ra - rb| < d < ra + rb). The two spheres meet on a rim circle at x = a of radius b;
// between the rays from the two centres through the rim, the rim is nearest. Exact.
float sdDeathStar(vec3 p3, float ra, float rb, float d)
{
    float a = (ra * ra - rb * rb + d * d) / (2.0 * d);
    float b = sqrt(max(ra * ra - a * a, 0.0));
    vec2 p = vec2(p3.x, length(p3.yz));
    if (p.x * b - p.y * a > d * max(b - p.y, 0.0)) return length(p - vec2(a, b));
    return max(length(p) - ra, rb - length(p - vec2(d, 0.0)));
}

// Horseshoe in the xy plane, open at -y: an arc of radius r whose half opening angle has
// sc = (sin, cos), continued at each end by a straight leg le long along its tangent; the
// cross-section is a rectangle of half sizes w (across the centre line in the plane, along z),
// flat at the legs' ends. Beyond the line from the centre through an arc's end a point is
// measured from the leg (along its direction t), else from the arc. Exact while the legs do
// not reach the y axis and r > w.x.
float sdHorseshoe(vec3 p, vec2 sc, float r, float le, vec2 w)
{
    p.x = abs(p.x);
    vec2 t = vec2(sc.y, -sc.x);
    float along = dot(p.xy, t);
    float s = (along > 0.0) ? dot(p.xy, sc) - r : length(p.xy) - r;
    vec3 q = vec3(along - le, abs(s) - w.x, abs(p.z) - w.y);
    return min(max(q.x, max(q.y, q.z)), 0.0) + length(max(q, 0.0));
}

// squared distance from p to the segment a-b (for the thin shells below)
float segmentDistance2(vec3 p, vec3 a, vec3 b)
{
    vec3 ba = b - a;
    vec3 pa = p - a;
    vec3 q = pa - ba * clamp(dot(pa, ba) / dot(ba, ba), 0.0, 1.0);
    return dot(q, q);
}

// Triangle a, b, c as a plate t thick on each side (2t in all): the distance to the triangle
// (to its plane where p is over it, else to the nearest edge) minus t. Exact.
float sdTriangle(vec3 p, vec3 a, vec3 b, vec3 c, float t)
{
    vec3 n = cross(b - a, c - a);
    bool over = dot(cross(b - a, n), p - a) <= 0.0 && dot(cross(c - b, n), p - b) <= 0.0
                && dot(cross(a - c, n), p - c) <= 0.0;
    float s = dot(n, p - a);
    float d2 = over ? s * s / dot(n, n)
                    : min(min(segmentDistance2(p, a, b), segmentDistance2(p, b, c)),
                          segmentDistance2(p, c, a));
    return sqrt(d2) - t;
}

// Planar convex quad a, b, c, d (in order) as a plate t thick on each side: as sdTriangle.
// Exact.
float sdQuad(vec3 p, vec3 a, vec3 b, vec3 c, vec3 d, float t)
{
    vec3 n = cross(b - a, d - a);
    bool over = dot(cross(b - a, n), p - a) <= 0.0 && dot(cross(c - b, n), p - b) <= 0.0
                && dot(cross(d - c, n), p - c) <= 0.0 && dot(cross(a - d, n), p - d) <= 0.0;
    float s = dot(n, p - a);
    float d2 = over ? s * s / dot(n, n)
                    : min(min(segmentDistance2(p, a, b), segmentDistance2(p, b, c)),
                          min(segmentDistance2(p, c, d), segmentDistance2(p, d, a)));
    return sqrt(d2) - t;
}

// Regular tetrahedron, r = centre to each face; vertices toward (-1,-1,-1), (-1,1,1),
// (1,-1,1), (1,1,-1). The farthest face plane: exact inside, a bound outside.
float sdTetrahedron(vec3 p, float r)
{
    return max(max(p.x + p.y + p.z, p.x - p.y - p.z), max(p.y - p.x - p.z, p.z - p.x - p.y))
           * 0.57735027 - r;
}

// Regular dodecahedron, r = centre to each face; vertices toward (+-1, +-1, +-1) and
// (0, +-1/phi, +-phi) with its cyclic permutations, so the face normals are (0, phi, 1) and its
// cyclic permutations, signs folded by abs. Exact inside, a bound outside.
float sdDodecahedron(vec3 p, float r)
{
    const vec2 n = vec2(0.85065081, 0.52573111);  // (phi, 1) / sqrt(1 + phi^2)
    p = abs(p);
    return max(max(dot(p, vec3(0.0, n.x, n.y)), dot(p, vec3(n.y, 0.0, n.x))),
               dot(p, vec3(n.x, n.y, 0.0))) - r;
}

// Regular icosahedron, r = centre to each face; vertices toward (0, +-1, +-phi) and its cyclic
// permutations, so the face normals are (1, 1, 1) and (0, phi, 1/phi) with its cyclic
// permutations (all of length sqrt(3)), signs folded by abs. Exact inside, a bound outside.
float sdIcosahedron(vec3 p, float r)
{
    const vec2 n = vec2(1.61803399, 0.61803399);  // (phi, 1/phi)
    p = abs(p);
    float m = max(max(p.x + p.y + p.z, dot(p, vec3(0.0, n.x, n.y))),
                  max(dot(p, vec3(n.y, 0.0, n.x)), dot(p, vec3(n.x, n.y, 0.0))));
    return m * 0.57735027 - r;
}
