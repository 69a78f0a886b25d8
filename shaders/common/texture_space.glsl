// Texture space (docs/design.md "Units and spaces"):
// E = normalize(inverse([dP/du, dP/dv, n * sqrt(|dP/du| |dP/dv|)]) * e), by the adjugate (cross
// products) so a degenerate frame is detected instead of inverted: the rows of the inverse are
// (B x N', N' x T, T x B) / det, and only the direction is kept, so det enters through its sign.
// Degenerate (vec3(0) returned) when |det| <= 1e-6 |T| |B| |N'| (the sine of the frame's angles
// below 1e-6), when a length is zero or not finite, or e = 0.
// One source: app/core/mesh.cpp compiles this file as C++ over GLM (plab::toTextureSpace), so the
// CPU (probe, cross-section, tests) and the shader share the transform and its threshold.
// Written in the common subset of GLSL 4.50 and C++/GLM (shaders/techniques/common.glsl).

// Finite and > 0 (false for NaN, zero, negative and infinite x).
bool plabPositiveFinite(float x) { return x > 0.0f && x <= 3.0e38f; }

vec3 plabToTextureSpace(vec3 dPdu, vec3 dPdv, vec3 n, vec3 e) {
    float lu = length(dPdu);
    float lv = length(dPdv);
    float ln = length(n);
    float le = length(e);
    if (!plabPositiveFinite(lu) || !plabPositiveFinite(lv) || !plabPositiveFinite(ln) || !plabPositiveFinite(le))
        return vec3(0.0f);
    // Unit-scaled columns keep every product in range; the relative threshold is then 1e-6.
    vec3 T = dPdu / lu;
    vec3 B = dPdv / lv;
    vec3 N = n / ln;
    float su = 1.0f / lu;  // inverse(M) rows of the unscaled frame: row i of the unit one over |column i|
    float sv = 1.0f / lv;
    float sn = 1.0f / (sqrt(lu) * sqrt(lv));
    vec3 c0 = cross(B, N);
    vec3 c1 = cross(N, T);
    vec3 c2 = cross(T, B);
    float det = dot(T, c0);
    if (!(abs(det) > 1e-6f)) return vec3(0.0f);
    vec3 eu = e / le;
    vec3 t = vec3(dot(c0, eu) * su, dot(c1, eu) * sv, dot(c2, eu) * sn) * sign(det);
    float len = length(t);
    if (!plabPositiveFinite(len)) return vec3(0.0f);
    return t / len;
}
