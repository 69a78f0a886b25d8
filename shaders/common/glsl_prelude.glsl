// What the shared technique source (techniques/*.glsl) needs from GLSL; the C++ twin defines the
// same three macros in app/core/technique.cpp.
#define PLAB_OUT(T) out T
#define PLAB_INOUT(T) inout T
#define PLAB_RECORD(uv, z)

// The portable cost of a technique (docs/design.md "Steps, fetches, iterations"): every texture
// read (the fetch functions of heightfield.glsl and structures.glsl add one each) and every pass
// through a technique's loops. plabRunTechnique resets both; the C++ twin has the same two as
// members (app/core/technique.cpp).
int plabFetchCount = 0;
int plabIterationCount = 0;
// The height reads' LOD under filter_reads (plabRunTechnique sets it from the footprint; 0: level 0).
float plabHeightLod = 0.0f;
