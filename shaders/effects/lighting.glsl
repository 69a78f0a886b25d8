// Effect `lighting` (core/effects.h bit 0): Blinn-Phong in texture space with the normal from the
// height map's gradient at the technique's uv, or, when the scene has a normal map
// (PLAB_NORMAL_MAP, core/variant.h), from the normal map at that uv: its texels were decoded at
// load into unit texture-space normals (core/normal_map.h), so here they are only renormalised
// after filtering. `lit` (1, or self_shadow's factor) scales the light's
// diffuse and specular terms; the ambient term stays. Included only when PLAB_EFFECT_LIGHTING.
// Guarded by its own #if (not at the #include) so the #line marker after the #include stays live.
#if PLAB_EFFECT_LIGHTING
#if PLAB_NORMAL_MAP
layout(binding = 6) uniform sampler2D uNormalMap;  // unit texture-space normals (u, v, z)
#else
layout(binding = 2) uniform sampler2D uHeightGradient;  // dh/du, dh/dv per uv unit
#endif
uniform vec3 uLightDirection;  // world, unit, toward the light
uniform vec3 uLightColor;
uniform float uAmbient;

vec3 plabBlinnPhong(vec3 albedo, vec2 uv, vec3 E, vec3 L, float lit, TechniqueParams p) {
#if PLAB_NORMAL_MAP
    // Bilinear between unit normals is shorter than 1, and zero where two neighbours oppose.
    vec3 m = textureLod(uNormalMap, uv, 0.0f).xyz;
    vec3 n = dot(m, m) > 1e-12f ? normalize(m) : vec3(0.0f, 0.0f, 1.0f);
#else
    vec2 g = textureLod(uHeightGradient, uv, 0.0f).rg;
    vec3 n = normalize(vec3(-p.heightScale * g.x, -p.heightScale * g.y, 1.0f));
#endif
    vec3 H = L + E;
    H = dot(H, H) > 0.0f ? normalize(H) : n;  // L == -E: no half vector
    float diffuse = max(dot(n, L), 0.0f);
    float specular = (diffuse > 0.0f) ? pow(max(dot(n, H), 0.0f), 48.0f) * 0.25f : 0.0f;
    return albedo * (uAmbient + lit * diffuse * uLightColor) + lit * specular * uLightColor;
}
#endif
