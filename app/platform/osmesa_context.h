// A headless GL 4.5 core context through OSMesa (Mesa's llvmpipe), made current on construction
// and with the glad loader initialised. Rendering goes to the renderer's own framebuffer; the
// OSMesa buffer is a 1x1 placeholder. One per thread.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace plab {

struct ContextError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class OsmesaContext {
public:
    OsmesaContext();  // throws ContextError
    ~OsmesaContext();
    OsmesaContext(const OsmesaContext&) = delete;
    OsmesaContext& operator=(const OsmesaContext&) = delete;

    std::string renderer() const;  // GL_RENDERER

private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

}  // namespace plab
