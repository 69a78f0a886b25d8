// Parallax mapping (Kaneko et al., ICAT 2001) and offset limiting (Welsh, Infiscape 2004), with the
// reference plane r of docs/design.md: Tn = To + s*(h(To) - r) * E.xy / E.z, and without the 1/E.z term
// for offset limiting. (The excerpt writes heightAt(Tn) where it means heightAt(To).)

// flat: no offset.
vec2 plabFlat(vec2 To) { return To; }

vec2 plabParallax(vec2 To, vec3 E, TechniqueParams p, PLAB_OUT(int) steps) {
    steps = 0;
    if (!plabEyeUsable(E)) return To;
    float h = heightAt(To);
    steps = 1;
    PLAB_RECORD(To, 0.0f);
    // max(E.z, eps) bounds the offset at grazing views: |offset| <= s * |E.xy| / eps.
    float k = p.heightScale * (h - p.referencePlane) / max(E.z, PLAB_PARALLAX_MIN_EZ);
    return To + vec2(E.x, E.y) * k;
}

vec2 plabOffsetLimited(vec2 To, vec3 E, TechniqueParams p, PLAB_OUT(int) steps) {
    steps = 0;
    if (!plabEyeUsable(E)) return To;
    float h = heightAt(To);
    steps = 1;
    PLAB_RECORD(To, 0.0f);
    return To + vec2(E.x, E.y) * (p.heightScale * (h - p.referencePlane));
}
