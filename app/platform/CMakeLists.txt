# plab_platform: contexts and the window system. OSMesa (the default) or EGL with no window for
# headless rendering (and, with the editor, GLFW windows and file watching). Makes a context
# current and loads GL through glad.
file(GLOB PLAB_PLATFORM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plab_platform STATIC ${PLAB_PLATFORM_SOURCES})
find_package(OpenGL REQUIRED COMPONENTS EGL)
target_link_libraries(plab_platform PUBLIC plab::glad PRIVATE OSMesa::OSMesa OpenGL::EGL glfw)
target_include_directories(plab_platform PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_compile_options(plab_platform PRIVATE ${PLAB_WARNINGS})
find_package(Threads REQUIRED)
target_link_libraries(plab_platform PUBLIC Threads::Threads)
