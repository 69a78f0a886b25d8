// A headless GL 4.5 core context, made current on construction with the glad loader initialised,
// through OSMesa (Mesa's llvmpipe, the default: results reproducible on any machine) or EGL with no
// window (a GPU's driver where one is present, `--gl egl`). Rendering goes to the renderer's own
// framebuffer. One per thread.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "platform/osmesa_context.h"

namespace plab {

enum class GlBackend { Osmesa, Egl };
// "osmesa", "egl"; nullopt for another name.
std::optional<GlBackend> glBackendFromName(std::string_view name);
const char* glBackendName(GlBackend backend);

class HeadlessContext {
public:
    virtual ~HeadlessContext() = default;
    virtual std::string renderer() const = 0;  // GL_RENDERER
    virtual GlBackend backend() const = 0;
};

// The EGL context: the device platform (EGL_EXT_platform_device) on the first device that is not
// Mesa's software one, else on the software one, else Mesa's surfaceless platform; a 4.5 core
// context current without a surface (EGL_KHR_surfaceless_context). Throws ContextError naming
// what is missing.
class EglContext final : public HeadlessContext {
public:
    EglContext();
    ~EglContext() override;
    EglContext(const EglContext&) = delete;
    EglContext& operator=(const EglContext&) = delete;
    std::string renderer() const override;
    GlBackend backend() const override { return GlBackend::Egl; }
    std::string platform() const;  // "device" or "surfaceless"

private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

// OsmesaContext behind the same interface.
class OsmesaHeadless final : public HeadlessContext {
public:
    std::string renderer() const override { return mContext.renderer(); }
    GlBackend backend() const override { return GlBackend::Osmesa; }

private:
    OsmesaContext mContext;
};

std::unique_ptr<HeadlessContext> makeHeadlessContext(GlBackend backend);

}  // namespace plab
