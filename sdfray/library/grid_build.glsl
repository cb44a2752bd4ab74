// sdfray GLSL -- the instances grid built on the GPU (compute shaders, GL 4.3)
//
// The passes of sdfray/grid_gpu.py, one program each: the file is compiled once per pass with
// `#define PASS_<NAME>` after the version line. The grid's layout and the argument for its
// bounds are sdfray/grid.py's; only the heavy per-entry work is here. Every value the shader
// later compares is computed as the shader computes it (float32, the cell centre as
// lo + (g + 0.5) * h), and every bound is rounded down a little more than float32 can err.
//
// Buffers (std430): balls (position, R) per slot, R = scale * radius + 3K; counts, starts and
// cursors per inner cell; the lists' slots and keys per entry; cells ivec4 per cell, the
// cells texture's texels (start, count, bound's bits, near's bits), inner then outer.

layout(local_size_x = 256) in;

uniform uint u_count;     // threads that do work (the rest return)
uniform vec3 u_lo;        // the inner grid's corner, cell edge, cells per axis
uniform float u_h;
uniform ivec3 u_dims;
uniform float u_grow;     // a ball's box is grown by this for the margin lists
uniform float u_radius;   // the copied shape's radius: a slot's key is |x - c| - scale * radius

// the thread's index over a 2-D dispatch (more than 65535 groups of 256 need a second axis)
uint threadIndex() {
    return gl_GlobalInvocationID.x + gl_GlobalInvocationID.y * gl_NumWorkGroups.x * 256u;
}

// The cells a ball's box grown by u_grow overlaps, clamped to the grid (as grid.py's _lists),
// widened by the float32 rounding of the inputs: a list can only hold a copy too many.
void ballCells(vec4 ball, out ivec3 a0, out ivec3 a1) {
    vec3 slack = 1e-6 * (abs(ball.xyz) + ball.w + abs(u_lo)) + 1e-6 * u_h;
    vec3 g = vec3(u_grow) + slack;
    a0 = clamp(ivec3(floor((ball.xyz - ball.w - g - u_lo) / u_h)), ivec3(0), u_dims - 1);
    a1 = clamp(ivec3(floor((ball.xyz + ball.w + g - u_lo) / u_h)), ivec3(0), u_dims - 1);
}

int cellIndex(ivec3 c) {
    return c.x + u_dims.x * (c.y + u_dims.y * c.z);
}

vec3 cellCentre(int i, vec3 lo, float h, ivec3 dims) {
    ivec3 g = ivec3(i % dims.x, (i / dims.x) % dims.y, i / (dims.x * dims.y));
    return lo + (vec3(g) + 0.5) * h;
}

const uint MAX_ADD = 1u << 26;  // a ball adds at most this to the total (MAX_ENTRIES)

#ifdef PASS_ZERO
// a buffer of u_count uints set to zero (on the GPU: no upload of zeros)
layout(std430, binding = 1) writeonly buffer Counts { uint counts[]; };
void main() {
    uint i = threadIndex();
    if (i < u_count) counts[i] = 0u;
}
#endif

#ifdef PASS_EXTENT
// per ball: how many entries its lists make; stats = (total, wrapped)
layout(std430, binding = 0) readonly buffer Balls { vec4 balls[]; };
layout(std430, binding = 2) buffer Stats { uint stats[]; };
void main() {
    uint i = threadIndex();
    if (i >= u_count) return;
    ivec3 a0, a1;
    ballCells(balls[i], a0, a1);
    ivec3 e = a1 - a0 + 1;
    uint add = min(uint(e.x) * uint(e.y), MAX_ADD);
    add = min(add * uint(e.z), MAX_ADD);  // both factors below 2^26 and 2^13: no wrap
    uint old = atomicAdd(stats[0], add);
    if (old + add < old) atomicOr(stats[1], 1u);
}
#endif

#ifdef PASS_COUNT
// per ball: one more entry in each cell its grown box overlaps
layout(std430, binding = 0) readonly buffer Balls { vec4 balls[]; };
layout(std430, binding = 1) buffer Counts { uint counts[]; };
void main() {
    uint i = threadIndex();
    if (i >= u_count) return;
    ivec3 a0, a1;
    ballCells(balls[i], a0, a1);
    for (int z = a0.z; z <= a1.z; z++)
        for (int y = a0.y; y <= a1.y; y++)
            for (int x = a0.x; x <= a1.x; x++) atomicAdd(counts[cellIndex(ivec3(x, y, z))], 1u);
}
#endif

#ifdef PASS_STATS
// per cell: stats[2] = the longest list, stats[3] = the cells that list something (a
// workgroup's reduction first: one atomic per group)
layout(std430, binding = 1) readonly buffer Counts { uint counts[]; };
layout(std430, binding = 2) buffer Stats { uint stats[]; };
shared uint s_max[256];
shared uint s_used[256];
void main() {
    uint i = threadIndex();
    uint c = i < u_count ? counts[i] : 0u;
    uint t = gl_LocalInvocationID.x;
    s_max[t] = c;
    s_used[t] = c > 0u ? 1u : 0u;
    barrier();
    for (uint s = 128u; s > 0u; s >>= 1) {
        if (t < s) {
            s_max[t] = max(s_max[t], s_max[t + s]);
            s_used[t] += s_used[t + s];
        }
        barrier();
    }
    if (t == 0u) {
        atomicMax(stats[2], s_max[0]);
        atomicAdd(stats[3], s_used[0]);
    }
}
#endif

#ifdef PASS_SCAN
// exclusive prefix sum of 1024 values per group (4 a thread, then the 256 partials in shared
// memory); each group's sum goes to sums[group] for the next level
layout(std430, binding = 1) readonly buffer Values { uint values[]; };
layout(std430, binding = 3) writeonly buffer Out { uint outs[]; };
layout(std430, binding = 4) writeonly buffer Sums { uint sums[]; };
shared uint s_part[256];
void main() {
    uint t = gl_LocalInvocationID.x;
    uint base = gl_WorkGroupID.x * 1024u + 4u * t;
    uint v[4];
    uint run = 0u;
    for (uint k = 0u; k < 4u; k++) {
        v[k] = base + k < u_count ? values[base + k] : 0u;
        run += v[k];
    }
    s_part[t] = run;
    barrier();
    for (uint s = 1u; s < 256u; s <<= 1) {  // Hillis-Steele, inclusive
        uint add = t >= s ? s_part[t - s] : 0u;
        barrier();
        s_part[t] += add;
        barrier();
    }
    uint acc = s_part[t] - run;
    for (uint k = 0u; k < 4u; k++) {
        if (base + k < u_count) outs[base + k] = acc;
        acc += v[k];
    }
    if (t == 255u) sums[gl_WorkGroupID.x] = s_part[255];
}
#endif

#ifdef PASS_SCAN_ADD
// the scanned group sums added back to each group's values
layout(std430, binding = 3) buffer Out { uint outs[]; };
layout(std430, binding = 4) readonly buffer Sums { uint sums[]; };
void main() {
    uint i = threadIndex();
    if (i >= u_count) return;
    outs[i] += sums[i / 1024u];
}
#endif

#ifdef PASS_SCATTER
// per ball: its slot and key into each of its cells' lists (in any order: sorted next)
layout(std430, binding = 0) readonly buffer Balls { vec4 balls[]; };
layout(std430, binding = 3) readonly buffer Starts { uint starts[]; };
layout(std430, binding = 4) buffer Cursors { uint cursors[]; };
layout(std430, binding = 5) writeonly buffer List { int list[]; };
layout(std430, binding = 6) writeonly buffer Keys { float keys[]; };
layout(std430, binding = 7) readonly buffer Scales { float scales[]; };
void main() {
    uint i = threadIndex();
    if (i >= u_count) return;
    vec4 ball = balls[i];
    float reach = scales[i] * u_radius;
    ivec3 a0, a1;
    ballCells(ball, a0, a1);
    for (int z = a0.z; z <= a1.z; z++)
        for (int y = a0.y; y <= a1.y; y++)
            for (int x = a0.x; x <= a1.x; x++) {
                int c = cellIndex(ivec3(x, y, z));
                uint e = starts[c] + atomicAdd(cursors[c], 1u);
                list[e] = int(i);
                keys[e] = length(u_lo + (vec3(x, y, z) + 0.5) * u_h - ball.xyz) - reach;
            }
}
#endif

#ifdef PASS_SORT
// per cell: its list sorted nearest first by (key, slot), an insertion sort (lists are short)
layout(std430, binding = 1) readonly buffer Counts { uint counts[]; };
layout(std430, binding = 3) readonly buffer Starts { uint starts[]; };
layout(std430, binding = 5) buffer List { int list[]; };
layout(std430, binding = 6) buffer Keys { float keys[]; };
void main() {
    uint i = threadIndex();
    if (i >= u_count) return;
    uint s = starts[i], n = counts[i];
    for (uint a = 1u; a < n; a++) {
        float k = keys[s + a];
        int v = list[s + a];
        uint b = a;
        while (b > 0u && (keys[s + b - 1u] > k || (keys[s + b - 1u] == k && list[s + b - 1u] > v))) {
            keys[s + b] = keys[s + b - 1u];
            list[s + b] = list[s + b - 1u];
            b--;
        }
        keys[s + b] = k;
        list[s + b] = v;
    }
}
#endif

#ifdef PASS_EDT
// one line of the grid along u_axis: the squared distance (in cells) to the nearest cell
// that lists something, from the previous axis's (Felzenszwalb and Huttenlocher's lower
// envelope of parabolas, exact); the first axis starts from the counts. Beside each distance
// the flat index of the cell it is measured to (the nearest listing cell: grid.py's
// _nearest_listing; -1 while none is on the line). v and z: scratch along the same line.
uniform int u_axis;
layout(std430, binding = 1) readonly buffer Counts { uint counts[]; };
layout(std430, binding = 8) readonly buffer Src { float src[]; };
layout(std430, binding = 9) writeonly buffer Dst { float dst[]; };
layout(std430, binding = 10) buffer V { int vs[]; };
layout(std430, binding = 11) buffer Z { float zs[]; };
layout(std430, binding = 13) readonly buffer SrcNearest { int srcNearest[]; };
layout(std430, binding = 14) writeonly buffer DstNearest { int dstNearest[]; };
const float FAR = 1e20;  // no cell on the line lists anything (yet)
float edtSample(uint at) {
    return u_axis == 0 ? (counts[at] > 0u ? 0.0 : FAR) : src[at];
}
int edtNearest(uint at) {
    return u_axis == 0 ? (counts[at] > 0u ? int(at) : -1) : srcNearest[at];
}
void main() {
    uint line = threadIndex();
    if (line >= u_count) return;
    uint nx = uint(u_dims.x), ny = uint(u_dims.y);
    uint base, stride, n;
    if (u_axis == 0) {
        base = line * nx; stride = 1u; n = nx;
    } else if (u_axis == 1) {
        base = line % nx + nx * ny * (line / nx); stride = nx; n = ny;
    } else {
        base = line; stride = nx * ny; n = uint(u_dims.z);
    }
    // the parabolas of the finite samples: v[k] their positions, z[k] (k >= 1, stored at
    // k - 1) where parabola k starts to be the lowest
    int k = -1;
    for (uint q = 0u; q < n; q++) {
        float fq = edtSample(base + q * stride);
        if (fq >= FAR) continue;
        float fqq = fq + float(q * q);
        float s = -FAR;
        while (k >= 0) {
            int vk = vs[base + uint(k) * stride];
            float fv = edtSample(base + uint(vk) * stride) + float(vk * vk);
            s = (fqq - fv) / (2.0 * float(int(q) - vk));
            if (k == 0 || s > zs[base + uint(k - 1) * stride]) break;
            k--;
        }
        k++;
        vs[base + uint(k) * stride] = int(q);
        if (k > 0) zs[base + uint(k - 1) * stride] = s;
    }
    if (k < 0) {
        for (uint q = 0u; q < n; q++) {
            dst[base + q * stride] = FAR;
            dstNearest[base + q * stride] = -1;
        }
        return;
    }
    int last = k, j = 0;
    for (uint q = 0u; q < n; q++) {
        while (j < last && zs[base + uint(j) * stride] < float(q)) j++;
        int vj = vs[base + uint(j) * stride];
        float d = float(int(q) - vj);
        dst[base + q * stride] = d * d + edtSample(base + uint(vj) * stride);
        dstNearest[base + q * stride] = edtNearest(base + uint(vj) * stride);
    }
}
#endif

#ifdef PASS_CELLS
// per inner cell: its texel (start, count, bound, near). bound = m + (edt - sqrt 3) h,
// near = m + h/2 for a cell that lists something, its bound for one that does not, and the
// start of an empty cell the nearest listing cell's (grid.py's), each a little under
uniform float u_margin;
layout(std430, binding = 1) readonly buffer Counts { uint counts[]; };
layout(std430, binding = 3) readonly buffer Starts { uint starts[]; };
layout(std430, binding = 8) readonly buffer Edt { float edt2[]; };
layout(std430, binding = 13) readonly buffer Nearest { int nearest[]; };
layout(std430, binding = 12) writeonly buffer Cells { ivec4 cells[]; };
const float EXACT = 1e30;
void main() {
    uint i = threadIndex();
    if (i >= u_count) return;
    uint c = counts[i];
    float gap = max(0.0, sqrt(edt2[i]) - 1.7320508);
    float bound = min((u_margin + gap * u_h) * (1.0 - 2e-6), EXACT);
    float near = c > 0u ? u_margin + 0.5 * u_h : bound;
    near = near - 2e-6 * abs(near) - 1e-6 * u_h;
    uint from = c > 0u || nearest[i] < 0 ? i : uint(nearest[i]);
    cells[i] = ivec4(int(starts[from]), int(c), floatBitsToInt(bound), floatBitsToInt(near));
}
#endif

#if defined(PASS_OUTER_PART) || defined(PASS_OUTER_MERGE)
// the outer grid: per cell the KEEP nearest centres to its centre by brute force, the copies
// cut into u_parts parts (a thread per cell and part, then a merge per cell)
#define KEEP 17
uniform vec3 u_outerLo;
uniform float u_outerH;
uniform ivec3 u_outerDims;
uniform uint u_parts;
uniform uint u_balls;      // N
uniform uint u_per;        // balls per part
layout(std430, binding = 0) readonly buffer Balls { vec4 balls[]; };
layout(std430, binding = 13) buffer PartD { float partD[]; };
layout(std430, binding = 14) buffer PartS { int partS[]; };

// (d2, slot) into the ascending top list of KEEP
void keepNearest(inout float d[KEEP], inout int s[KEEP], float d2, int slot) {
    if (d2 > d[KEEP - 1] || (d2 == d[KEEP - 1] && slot >= s[KEEP - 1])) return;
    int j = KEEP - 1;
    while (j > 0 && (d[j - 1] > d2 || (d[j - 1] == d2 && s[j - 1] > slot))) {
        d[j] = d[j - 1];
        s[j] = s[j - 1];
        j--;
    }
    d[j] = d2;
    s[j] = slot;
}
#endif

#ifdef PASS_OUTER_PART
void main() {
    uint cell = gl_GlobalInvocationID.x;  // (cells, parts): one part per row of groups
    if (cell >= u_count) return;
    uint part = gl_WorkGroupID.y;
    vec3 x = cellCentre(int(cell), u_outerLo, u_outerH, u_outerDims);
    float d[KEEP];
    int s[KEEP];
    for (int k = 0; k < KEEP; k++) { d[k] = 3e38; s[k] = 1 << 30; }
    float worst = 3e38;  // d[KEEP - 1]: most copies are farther, one compare each
    uint first = part * u_per, end = min(u_balls, first + u_per);
    for (uint j = first; j < end; j++) {
        vec3 e = balls[j].xyz - x;
        float d2 = dot(e, e);
        if (d2 < worst) {  // ties: the lower slot, which came first
            int k = KEEP - 1;
            while (k > 0 && d[k - 1] > d2) {
                d[k] = d[k - 1];
                s[k] = s[k - 1];
                k--;
            }
            d[k] = d2;
            s[k] = int(j);
            worst = d[KEEP - 1];
        }
    }
    uint out0 = (part * u_count + cell) * uint(KEEP);
    for (int k = 0; k < KEEP; k++) {
        partD[out0 + uint(k)] = d[k];
        partS[out0 + uint(k)] = s[k];
    }
}
#endif

#ifdef PASS_OUTER_MERGE
// per outer cell: the nearest of the parts' lists; LIST of them listed (all when N <= KEEP),
// nearest first by key, and the bound of the rest (grid.py's _nearest_lists, without dropping
// the listed that cannot be nearest), at least the cell's distance from the balls' box and
// the inner padding
uniform uint u_listed;      // entries per outer cell
uniform uint u_listFirst;   // the outer lists' first entry
uniform uint u_cellFirst;   // the outer cells' first texel
uniform float u_ballMax;    // the largest R (rounded up)
uniform vec3 u_boxLo;       // the balls' box
uniform vec3 u_boxHi;
uniform float u_pad;
uniform float u_blend;
uniform bool u_solid;
uniform float u_innerH;
layout(std430, binding = 5) writeonly buffer List { int list[]; };
layout(std430, binding = 7) readonly buffer Scales { float scales[]; };
layout(std430, binding = 12) writeonly buffer Cells { ivec4 cells[]; };
const float EXACT = 1e30;
void main() {
    uint cell = threadIndex();
    if (cell >= u_count) return;
    float d[KEEP];
    int s[KEEP];
    for (int k = 0; k < KEEP; k++) { d[k] = 3e38; s[k] = 1 << 30; }
    for (uint p = 0u; p < u_parts; p++) {
        uint at = (p * u_count + cell) * uint(KEEP);
        for (int k = 0; k < KEEP; k++) {
            float dk = partD[at + uint(k)];
            if (dk > d[KEEP - 1]) break;  // each part's list is ascending
            keepNearest(d, s, dk, partS[at + uint(k)]);
        }
    }
    vec3 x = cellCentre(int(cell), u_outerLo, u_outerH, u_outerDims);
    // rounding: the centre distances are float32 of coordinates of size about |x|
    float tol = 1e-5 * (abs(x.x) + abs(x.y) + abs(x.z) + u_outerH);
    float halfDiag = 0.8660254 * u_outerH;
    uint n = u_listed;
    float upper = 3e38;
    float key[KEEP];
    for (uint k = 0u; k < n; k++) {
        vec4 b = balls[s[k]];
        float dist = sqrt(d[k]);
        upper = min(upper, dist + halfDiag + (u_solid ? -b.w : b.w));
        key[k] = length(x - b.xyz) - scales[s[k]] * u_radius;
    }
    float rest = n < u_balls ? sqrt(d[n]) - halfDiag - u_ballMax - tol : 3e38;
    bool exact = rest > upper + tol + u_blend;
    float bound = exact ? EXACT : rest;
    float near = exact ? EXACT : rest + halfDiag - tol;
    ivec3 g = ivec3(cell % uint(u_outerDims.x), (cell / uint(u_outerDims.x)) % uint(u_outerDims.y),
                    cell / uint(u_outerDims.x * u_outerDims.y));
    vec3 low = u_outerLo + vec3(g) * u_outerH;
    vec3 gap = max(max(u_boxLo - (low + u_outerH), low - u_boxHi), 0.0);
    bound = min(max(bound, max(length(gap), u_pad) * (1.0 - 1e-5)), EXACT);
    near = min(near, EXACT);
    near = near - 2e-6 * abs(near) - 1e-6 * u_innerH;
    // nearest first by (key, slot): an insertion sort of the listed
    for (uint a = 1u; a < n; a++) {
        float kk = key[a];
        int v = s[a];
        uint b = a;
        while (b > 0u && (key[b - 1u] > kk || (key[b - 1u] == kk && s[b - 1u] > v))) {
            key[b] = key[b - 1u];
            s[b] = s[b - 1u];
            b--;
        }
        key[b] = kk;
        s[b] = v;
    }
    uint start = u_listFirst + cell * n;
    for (uint k = 0u; k < n; k++) list[start + k] = s[k];
    cells[u_cellFirst + cell] = ivec4(int(start), int(n), floatBitsToInt(bound),
                                      floatBitsToInt(near));
}
#endif
