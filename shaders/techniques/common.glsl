// Shared by GLSL and the C++ twins (app/core/technique.cpp includes this very file): the technique
// ids, the parameter block, the hard caps and the guards every technique starts with.
// Written in the common subset of GLSL 4.50 and C++/GLM: float literals carry `f`, no swizzles,
// out-parameters through PLAB_OUT(T), sample recording through PLAB_RECORD(uv, z) (a no-op in
// GLSL), heights through `float heightAt(vec2 uv)`, which the includer defines.
// Conventions: DESIGN.md "Units and spaces" (E toward the eye, relief z = s*(h - r)).

#define PLAB_TECH_FLAT 0
#define PLAB_TECH_PARALLAX 1
#define PLAB_TECH_OFFSET_LIMITED 2
#define PLAB_TECH_STEEP 3
#define PLAB_TECH_POM 4
#define PLAB_TECH_RELIEF 5
#define PLAB_TECH_SECANT 6

// Hard caps on every loop (app/core/limits.h: kMaxStepsCap, kMaxRefineCap; a test checks them).
#define PLAB_MAX_STEPS_CAP 256
#define PLAB_MAX_REFINE_CAP 32
// Smallest E.z that plain parallax divides by: |offset| <= s * |E.xy| / PLAB_PARALLAX_MIN_EZ.
#define PLAB_PARALLAX_MIN_EZ 1e-3f
// Below this E.z (or for a non-finite or zero E) a marching technique returns To with 0 steps:
// the view is back-facing or so grazing that the ray never meets the slab within the map's range.
#define PLAB_MIN_EZ 1e-7f

struct TechniqueParams {
    float heightScale;     // s >= 0, uv units
    float referencePlane;  // r in [0, 1]: the height that lies on the polygon
    int minSteps;          // POM: layer count seen head-on
    int maxSteps;          // steep/relief/secant: linear steps; POM: layers at grazing angles
    int refineSteps;       // relief: binary steps; secant: secant steps
};

// True when E can be marched: finite, E.z >= PLAB_MIN_EZ (E is expected to be unit length).
bool plabEyeUsable(vec3 E) {
    // (x == x) is false only for NaN; the abs() bound rejects infinities.
    bool finite = (E.x == E.x) && (E.y == E.y) && (E.z == E.z) && abs(E.x) <= 1e30f &&
                  abs(E.y) <= 1e30f && abs(E.z) <= 1e30f;
    return finite && E.z >= PLAB_MIN_EZ;
}

int plabClampSteps(int n, int cap) { return min(max(n, 1), cap); }
