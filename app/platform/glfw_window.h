// A GLFW window with a current GL 4.5 core context (glad loaded through glfwGetProcAddress),
// vsync on, and the few window-system events the editor needs (dropped files, close requests).
// No rendering and no UI here; input for the UI goes through ImGui's GLFW backend.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "platform/osmesa_context.h"  // ContextError

struct GLFWwindow;

namespace plab {

class GlfwWindow {
public:
    // Throws ContextError ("no display" when GLFW cannot reach a window system).
    GlfwWindow(const std::string& title, int width, int height);
    ~GlfwWindow();
    GlfwWindow(const GlfwWindow&) = delete;
    GlfwWindow& operator=(const GlfwWindow&) = delete;

    GLFWwindow* handle() const { return mWindow; }
    struct Size {
        int width = 0, height = 0;
    };
    // Plain ints, not GLM: GLM's ABI changes with GLM_FORCE_CTOR_INIT, which core sets publicly.
    Size framebufferSize() const;
    void setTitle(const std::string& title);
    bool closeRequested() const;
    void clearCloseRequest();
    void swapBuffers();

    // Waits up to `seconds` for an event (0: just polls); returns at once when one is queued.
    static void waitEvents(double seconds);
    // Wakes waitEvents from any thread.
    static void postEmptyEvent();

    // Paths dropped onto the window since the last call.
    std::vector<std::string> takeDroppedPaths();
    // Counts input and window events (mouse, keys, resize, expose, focus, drop): the editor
    // redraws only when it moves. Install before ImGui's GLFW backend, which chains to these.
    uint64_t eventCount() const { return mEvents; }

private:
    static void onDrop(GLFWwindow* window, int count, const char** paths);
    static void countEvent(GLFWwindow* window);
    GLFWwindow* mWindow = nullptr;
    std::vector<std::string> mDropped;
    uint64_t mEvents = 0;
};

}  // namespace plab
