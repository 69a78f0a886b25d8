// Shared by GLSL and the C++ twins (app/core/technique.cpp includes this very file): the technique
// ids, the hard caps and the guards every technique starts with.
// Written in the common subset of GLSL 4.50 and C++/GLM: float literals carry `f`, no swizzles,
// out-parameters through PLAB_OUT(T), sample recording through PLAB_RECORD(uv, z) (a no-op in
// GLSL), heights through `float heightAt(vec2 uv)`, which the includer defines, as it defines the
// parameter struct TechniqueParams (techniques/params.glsl: GLSL includes it through
// common/params_block.glsl, its std140 uniform block; C++ through app/core/technique_params.h).
// The structure-based techniques also need, from the includer (GLSL: samplers in parallax.frag; C++: the core
// structures in technique.cpp's Twin): `vec4 patchCornersAt(ivec2 cell, bool repeat)` (the four
// corner heights of a level-0 patch cell, one textureGather), `vec2 maxMinAt(int level, int index)` (a node's max and min, core/max_pyramid.h, levels one after another in one flat array; its root's max is TechniqueParams::pyramidMax),
// `float coneAt(ivec2 cell)` (cone ratio of a patch cell, core/cone_map.h) and
// `float distanceAt(vec3 uvw)` (distance volume at uv and height level w, core/distance_volume.h).
// Conventions: docs/design.md "Units and spaces" (E toward the eye, relief z = s*(h - r)).

// i mod n in [0, n) for |i| < 2^23 and 1 <= n <= 2^23, without an integer division (a SIMD machine
// has none and divides lane by lane; GLSL's % of negatives is undefined anyway): float(i) is exact,
// the float quotient's floor is off by at most one, and the two corrections make the result exact.
int plabWrapIndex(int i, int n) {
    int c = i - n * int(floor(float(i) / float(n)));
    if (c < 0) c += n;
    if (c >= n) c -= n;
    return c;
}

// floor(log2(x)) for a normal, finite x > 0, exactly: its IEEE-754 exponent (-127 for x below
// float's normal range, 0 and denormals included). Cheaper than log2(), which llvmpipe evaluates as a
// polynomial, and exact where log2() rounds to the integer beside it.
int plabFloorLog2(float x) { return (floatBitsToInt(x) >> 23) - 127; }
// ceil(log2(x)) for a normal, finite x > 0, exactly (the exponent, plus one unless x is a power of two).
int plabCeilLog2(float x) { return plabFloorLog2(x) + ((floatBitsToInt(x) & 0x7fffff) != 0 ? 1 : 0); }

#define PLAB_TECH_FLAT 0
#define PLAB_TECH_PARALLAX 1
#define PLAB_TECH_OFFSET_LIMITED 2
#define PLAB_TECH_STEEP 3
#define PLAB_TECH_POM 4
#define PLAB_TECH_RELIEF 5
#define PLAB_TECH_SECANT 6
#define PLAB_TECH_CONE 7
#define PLAB_TECH_DISTANCE 8
#define PLAB_TECH_MAXMIP 9

// Hard caps on every loop (app/core/limits.h: kMaxStepsCap, kMaxRefineCap; a test checks them).
#define PLAB_MAX_STEPS_CAP 256
#define PLAB_MAX_REFINE_CAP 32
// No loop here has a trip count of 32 or less that the compiler can prove: Mesa's compiler (NIR)
// unrolls such a loop whole when its body is small, and llvmpipe then runs every unrolled body in
// every pixel, needed or not, because it executes both sides of a branch, masked, and never jumps
// over code that no lane of its 8-wide group needs. A clamp such as min(refine, 32) is such a
// proof. So the refinement loops (refine_steps, which the core clamps to [0, PLAB_MAX_REFINE_CAP]
// before it reaches a shader: core/limits.h, TechniqueSettings::sanitized) break at the setting
// itself under this larger hard cap. Measured side by side on llvmpipe (the four perspective bench
// scenes): relief at 4 layers + 3 halvings went from 3.74x to 1.77x flat's time, and maxmip,
// whose patch-root fallback halved a constant 32 times, from 3.75x to 3.05x.
#define PLAB_REFINE_LOOP_CAP 256
// maxmip's traversal visits nodes, not layers: its own cap (kMaxmipCap).
#define PLAB_MAXMIP_CAP 1024
// Smallest E.z that plain parallax divides by: |offset| <= s * |E.xy| / PLAB_PARALLAX_MIN_EZ.
#define PLAB_PARALLAX_MIN_EZ 1e-3f
// Below this E.z (or for a non-finite or zero E) a marching technique returns To with 0 steps:
// the view is back-facing or so grazing that the ray never meets the slab within the map's range.
#define PLAB_MIN_EZ 1e-7f

// True when E can be marched: finite, E.z >= PLAB_MIN_EZ (E is expected to be unit length).
bool plabEyeUsable(vec3 E) {
    // (x == x) is false only for NaN; the abs() bound rejects infinities.
    bool finite = (E.x == E.x) && (E.y == E.y) && (E.z == E.z) && abs(E.x) <= 1e30f &&
                  abs(E.y) <= 1e30f && abs(E.z) <= 1e30f;
    return finite && E.z >= PLAB_MIN_EZ;
}

int plabClampSteps(int n, int cap) { return min(max(n, 1), cap); }

// The height reads' LOD under filter_reads: log2 of the footprint's longer side in texels (GL's
// scale factor rho, GL 4.5 spec 8.14.1), at most the last level; 0 (level 0) where the limit is
// off, the map is magnified (rho <= 1) or the footprint unknown or not finite.
float plabFootprintLod(vec4 footprint, TechniqueParams p) {
    if (p.filterReads == 0 || p.heightLevels < 2) return 0.0f;
    float W = float(p.mapWidth);
    float H = float(p.mapHeight);
    float rx = sqrt(footprint.x * W * footprint.x * W + footprint.y * H * footprint.y * H);
    float ry = sqrt(footprint.z * W * footprint.z * W + footprint.w * H * footprint.w * H);
    float rho = max(rx, ry);
    if (!(rho > 1.0f) || !(rho < 1e30f)) return 0.0f;
    return min(log2(rho), float(p.heightLevels - 1));
}

// The pixel's footprint, the techniques' `footprint` input: (dFdx(To), dFdy(To)) in uv per screen
// pixel, the columns of J = dTo/d(x, y) (core/screen_error.h); all zero where it is unknown.
// The screen length, in pixels, of the uv vector d: |J^-1 d|; -1 where J is unknown, singular
// (|det J| <= 1e-4 |J|^2, kSingularFootprint: a silhouette pixel) or not finite.
float plabScreenLength(vec4 footprint, vec2 d) {
    float a = footprint.x;  // J = [a b; c e]: column dx = (a, c), column dy = (b, e)
    float c = footprint.y;
    float b = footprint.z;
    float e = footprint.w;
    float det = a * e - b * c;
    float frob = a * a + b * b + c * c + e * e;
    if (!(abs(det) > 1e-4f * frob) || !(frob < 1e30f)) return -1.0f;
    float qx = (e * d.x - b * d.y) / det;
    float qy = (a * d.y - c * d.x) / det;
    float len = sqrt(qx * qx + qy * qy);
    return len == len ? len : -1.0f;
}

// The entry point's view of E: unit length when finite and non-zero, else (0, 0, 0) (unusable).
// Scaled by its largest component first, so neither 1e-30 nor 1e30 over- or underflows. Every
// technique's bound (|offset| <= s |E.xy| for offset limiting, ...) is stated for a unit E; an
// unnormalised E (a caller's slip, or interpolation) must not scale the offset.
vec3 plabNormalizeEye(vec3 E) {
    float m = max(abs(E.x), max(abs(E.y), abs(E.z)));
    if (!(m > 0.0f) || !(m <= 3.0e38f)) return vec3(0.0f);  // zero, NaN or infinite
    vec3 e = E / m;
    return e / length(e);
}
