// Effect `silhouette_clip` (core/effects.h bit 2): under `clamp` the relief ends at the map's edge;
// a fragment whose technique uv left [0, 1]^2 sees past it and is discarded, so the silhouette of
// the relief shows (Policarpo et al. 2005, Oliveira & Policarpo 2005 clip the same way).
// Guarded by its own #if (not at the #include) so the #line marker after the #include stays live.
#if PLAB_EFFECT_SILHOUETTE_CLIP
bool plabOutsideMap(vec2 uv) {
    return uv.x < 0.0f || uv.y < 0.0f || uv.x > 1.0f || uv.y > 1.0f;
}
#endif
