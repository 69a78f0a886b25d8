# plab_gl: GL objects, shader assembly (#include, #line tables), the renderer. Links the core and
# the glad loader; never the window system (a context is made current by plab_platform).
file(GLOB PLAB_GL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plab_gl STATIC ${PLAB_GL_SOURCES})
target_link_libraries(plab_gl PUBLIC plab_core plab::glad PRIVATE fmt::fmt)
target_compile_options(plab_gl PRIVATE ${PLAB_WARNINGS})
target_compile_definitions(plab_gl PRIVATE PLAB_SOURCE_SHADERS_DIR="${PROJECT_SOURCE_DIR}/shaders")
