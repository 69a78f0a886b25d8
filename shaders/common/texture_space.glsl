// Texture space (docs/design.md "Units and spaces"):
// E = normalize(inverse([dP/du, dP/dv, n * sqrt(|dP/du| |dP/dv|)]) * e), by Cramer's rule (cross
// products) so a degenerate frame is detected instead of inverted.
// Mirrors plab::toTextureSpace (app/core/mesh.cpp). Returns vec3(0) when degenerate.
vec3 plabToTextureSpace(vec3 dPdu, vec3 dPdv, vec3 n, vec3 e) {
    float lu = length(dPdu), lv = length(dPdv);
    vec3 N = normalize(n) * sqrt(lu * lv);
    vec3 c0 = cross(dPdv, N), c1 = cross(N, dPdu), c2 = cross(dPdu, dPdv);
    float det = dot(dPdu, c0);
    // Relative threshold: det scales as (lu * lv)^2 for a well-formed frame.
    if (!(abs(det) > 1e-6f * lu * lv * lu * lv) || !(length(e) > 0.0f)) return vec3(0.0f);
    vec3 t = vec3(dot(c0, e), dot(c1, e), dot(c2, e)) / det;
    float len = length(t);
    return len > 0.0f ? t / len : vec3(0.0f);
}
