// GLFW 3.3 window creation for GL 4.5 core; glad loads GL through glfwGetProcAddress.
#include "platform/glfw_window.h"

#include <string>

#include <glad/gl.h>
// After glad: glfw3.h must not pull in a second GL header.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace plab {

namespace {
std::string gLastGlfwError;
void onGlfwError(int, const char* description) { gLastGlfwError = description ? description : ""; }
}  // namespace

GlfwWindow::GlfwWindow(const std::string& title, int width, int height) {
    glfwSetErrorCallback(onGlfwError);
    if (!glfwInit()) throw ContextError("no display (" + gLastGlfwError + ")");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    glfwWindowHint(GLFW_DEPTH_BITS, 0);  // the scene has its own depth buffer
    mWindow = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!mWindow) {
        glfwTerminate();
        throw ContextError("cannot create a GL 4.5 core window (" + gLastGlfwError + ")");
    }
    glfwMakeContextCurrent(mWindow);
    if (!gladLoadGL(glfwGetProcAddress)) {
        glfwDestroyWindow(mWindow);
        glfwTerminate();
        throw ContextError("glad: cannot load GL 4.5 entry points through GLFW");
    }
    glfwSwapInterval(1);  // vsync
    glfwSetWindowUserPointer(mWindow, this);
    glfwSetDropCallback(mWindow, onDrop);
    glfwSetCursorPosCallback(mWindow, [](GLFWwindow* w, double, double) { countEvent(w); });
    glfwSetMouseButtonCallback(mWindow, [](GLFWwindow* w, int, int, int) { countEvent(w); });
    glfwSetScrollCallback(mWindow, [](GLFWwindow* w, double, double) { countEvent(w); });
    glfwSetKeyCallback(mWindow, [](GLFWwindow* w, int, int, int, int) { countEvent(w); });
    glfwSetCharCallback(mWindow, [](GLFWwindow* w, unsigned int) { countEvent(w); });
    glfwSetCursorEnterCallback(mWindow, [](GLFWwindow* w, int) { countEvent(w); });
    glfwSetWindowFocusCallback(mWindow, [](GLFWwindow* w, int) { countEvent(w); });
    glfwSetFramebufferSizeCallback(mWindow, [](GLFWwindow* w, int, int) { countEvent(w); });
    glfwSetWindowRefreshCallback(mWindow, [](GLFWwindow* w) { countEvent(w); });
    glfwSetWindowCloseCallback(mWindow, [](GLFWwindow* w) { countEvent(w); });
}

void GlfwWindow::countEvent(GLFWwindow* window) {
    if (auto* self = static_cast<GlfwWindow*>(glfwGetWindowUserPointer(window))) ++self->mEvents;
}

GlfwWindow::~GlfwWindow() {
    if (mWindow) glfwDestroyWindow(mWindow);
    glfwTerminate();
}

GlfwWindow::Size GlfwWindow::framebufferSize() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(mWindow, &w, &h);
    return {w, h};
}

void GlfwWindow::setTitle(const std::string& title) { glfwSetWindowTitle(mWindow, title.c_str()); }
bool GlfwWindow::closeRequested() const { return glfwWindowShouldClose(mWindow) != 0; }
void GlfwWindow::clearCloseRequest() { glfwSetWindowShouldClose(mWindow, GLFW_FALSE); }
void GlfwWindow::swapBuffers() { glfwSwapBuffers(mWindow); }

void GlfwWindow::waitEvents(double seconds) {
    if (seconds <= 0.0)
        glfwPollEvents();
    else
        glfwWaitEventsTimeout(seconds);
}

void GlfwWindow::postEmptyEvent() { glfwPostEmptyEvent(); }

std::vector<std::string> GlfwWindow::takeDroppedPaths() {
    std::vector<std::string> out;
    out.swap(mDropped);
    return out;
}

void GlfwWindow::onDrop(GLFWwindow* window, int count, const char** paths) {
    auto* self = static_cast<GlfwWindow*>(glfwGetWindowUserPointer(window));
    if (!self) return;
    for (int i = 0; i < count; ++i) self->mDropped.emplace_back(paths[i]);
    ++self->mEvents;
}

}  // namespace plab
