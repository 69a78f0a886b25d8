// EglContext (platform/headless_context.h): EGL 1.5 with the device or surfaceless platform, no
// surface, glad loading through eglGetProcAddress. The EGL entry points beyond 1.4 are looked up
// at run time, so a libEGL without an extension fails with its name rather than at link time.
#include <cstring>
#include <vector>

#include <glad/gl.h>
// After glad: EGL's headers include no GL header, and eglext.h needs the platform typedefs only.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include "platform/headless_context.h"

namespace plab {

std::optional<GlBackend> glBackendFromName(std::string_view name) {
    if (name == "osmesa") return GlBackend::Osmesa;
    if (name == "egl") return GlBackend::Egl;
    return std::nullopt;
}

const char* glBackendName(GlBackend backend) { return backend == GlBackend::Egl ? "egl" : "osmesa"; }

std::unique_ptr<HeadlessContext> makeHeadlessContext(GlBackend backend) {
    if (backend == GlBackend::Egl) return std::make_unique<EglContext>();
    return std::make_unique<OsmesaHeadless>();
}

namespace {
bool hasExtension(const char* list, const char* name) {
    if (!list) return false;
    const size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

GLADapiproc loadProc(const char* name) { return reinterpret_cast<GLADapiproc>(eglGetProcAddress(name)); }
}  // namespace

struct EglContext::Impl {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    std::string platform;
};

EglContext::EglContext() : mImpl(std::make_unique<Impl>()) {
    const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto getPlatformDisplay =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!getPlatformDisplay) throw ContextError("EGL: no eglGetPlatformDisplayEXT (EGL_EXT_platform_base)");
    // The device platform: a GPU with no window system (NVIDIA's and Mesa's drivers both offer it).
    if (hasExtension(clientExtensions, "EGL_EXT_platform_device")) {
        auto queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
        auto queryDeviceString =
            reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
        EGLint count = 0;
        if (queryDevices && queryDeviceString && queryDevices(0, nullptr, &count) && count > 0) {
            std::vector<EGLDeviceEXT> devices(static_cast<size_t>(count));
            queryDevices(count, devices.data(), &count);
            EGLDeviceEXT chosen = nullptr, software = nullptr;
            for (EGLDeviceEXT d : devices) {
                const bool isSoftware = hasExtension(queryDeviceString(d, EGL_EXTENSIONS), "EGL_MESA_device_software");
                if (isSoftware && !software) software = d;
                if (!isSoftware && !chosen) chosen = d;
            }
            if (!chosen) chosen = software;
            if (chosen) {
                mImpl->display = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, chosen, nullptr);
                mImpl->platform = "device";
            }
        }
    }
    if (mImpl->display == EGL_NO_DISPLAY && hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless")) {
        mImpl->display = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        mImpl->platform = "surfaceless";
    }
    if (mImpl->display == EGL_NO_DISPLAY)
        throw ContextError("EGL: no device or surfaceless platform (EGL_EXT_platform_device, "
                           "EGL_MESA_platform_surfaceless)");
    EGLint major = 0, minor = 0;
    if (!eglInitialize(mImpl->display, &major, &minor))
        throw ContextError("EGL: eglInitialize failed on the " + mImpl->platform + " platform");
    if (!hasExtension(eglQueryString(mImpl->display, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context"))
        throw ContextError("EGL: the display has no EGL_KHR_surfaceless_context");
    if (!eglBindAPI(EGL_OPENGL_API)) throw ContextError("EGL: no desktop OpenGL API (eglBindAPI)");
    const EGLint configAttribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configs = 0;
    eglChooseConfig(mImpl->display, configAttribs, &config, 1, &configs);
    const EGLint contextAttribs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                     EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    // EGL_KHR_no_config_context lets a context have no config where the display offers none.
    mImpl->context = eglCreateContext(mImpl->display, configs > 0 ? config : EGLConfig(nullptr), EGL_NO_CONTEXT,
                                      contextAttribs);
    if (mImpl->context == EGL_NO_CONTEXT) throw ContextError("EGL: cannot create a GL 4.5 core context");
    if (!eglMakeCurrent(mImpl->display, EGL_NO_SURFACE, EGL_NO_SURFACE, mImpl->context))
        throw ContextError("EGL: cannot make the context current without a surface");
    if (!gladLoadGL(loadProc)) throw ContextError("glad: cannot load GL 4.5 entry points through EGL");
}

EglContext::~EglContext() {
    if (!mImpl || mImpl->display == EGL_NO_DISPLAY) return;
    eglMakeCurrent(mImpl->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (mImpl->context != EGL_NO_CONTEXT) eglDestroyContext(mImpl->display, mImpl->context);
    eglTerminate(mImpl->display);
}

std::string EglContext::renderer() const {
    const auto* s = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return s ? s : "unknown";
}

std::string EglContext::platform() const { return mImpl->platform; }

}  // namespace plab
