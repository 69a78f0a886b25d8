// OSMesaCreateContextAttribs with a 4.5 core profile; glad loads through OSMesaGetProcAddress.
#include "platform/osmesa_context.h"

#include <vector>

#include <glad/gl.h>
// After glad: osmesa.h includes GL/gl.h, whose guards glad's header has already set.
#include <GL/osmesa.h>

namespace plab {

struct OsmesaContext::Impl {
    OSMesaContext context = nullptr;
    std::vector<unsigned char> buffer = std::vector<unsigned char>(4 * 4, 0);
};

static GLADapiproc loadProc(const char* name) {
    return reinterpret_cast<GLADapiproc>(OSMesaGetProcAddress(name));
}

OsmesaContext::OsmesaContext() : mImpl(std::make_unique<Impl>()) {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24,
                           OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 4,
                           OSMESA_CONTEXT_MINOR_VERSION, 5, 0};
    mImpl->context = OSMesaCreateContextAttribs(attribs, nullptr);
    if (!mImpl->context) throw ContextError("OSMesa: cannot create a GL 4.5 core context");
    if (!OSMesaMakeCurrent(mImpl->context, mImpl->buffer.data(), GL_UNSIGNED_BYTE, 1, 1))
        throw ContextError("OSMesa: cannot make the context current");
    if (!gladLoadGL(loadProc)) throw ContextError("glad: cannot load GL 4.5 entry points through OSMesa");
}

OsmesaContext::~OsmesaContext() {
    if (mImpl && mImpl->context) OSMesaDestroyContext(mImpl->context);
}

std::string OsmesaContext::renderer() const {
    const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return s ? s : "unknown";
}

}  // namespace plab
