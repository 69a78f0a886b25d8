// What the shared technique source (techniques/*.glsl) needs from GLSL; the C++ twin defines the
// same three macros in app/core/technique.cpp.
#define PLAB_OUT(T) out T
#define PLAB_INOUT(T) inout T
#define PLAB_RECORD(uv, z)
