// The gl tier's context is the backend PLAB_GL names (gl.TwinOnEgl runs the twin suite with
// PLAB_GL=egl: without this it would pass on OSMesa just the same if the variable were ignored).
#include <cstdlib>
#include <string>

#include "gl_fixture.h"

namespace plab::test {
namespace {

TEST(HeadlessContext, IsTheBackendPlabGlNames) {
    const char* gl = std::getenv("PLAB_GL");
    const GlBackend expected = gl && std::string(gl) == "egl" ? GlBackend::Egl : GlBackend::Osmesa;
    EXPECT_EQ(glContext().backend(), expected);
    EXPECT_NE(glContext().renderer(), "unknown");
    glRenderer();  // the renderer builds its programs on it
}

}  // namespace
}  // namespace plab::test
