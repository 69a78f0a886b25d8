# plab_editor: the live editor (window, ImGui backends, panels, hot reload). Over ui, platform,
# measure (the accuracy panel), gl, io and core; the command line (plab_cli) only parses `plab edit`'s options and calls it.
file(GLOB PLAB_EDITOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plab_editor STATIC ${PLAB_EDITOR_SOURCES})
target_link_libraries(plab_editor PUBLIC plab_ui plab_platform plab_measure plab_gl plab_io plab_core PRIVATE glfw fmt::fmt)
target_include_directories(plab_editor PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_compile_options(plab_editor PRIVATE ${PLAB_WARNINGS})
