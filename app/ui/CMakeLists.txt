# plab_ui: the editor's Dear ImGui panels and its GL-free state (core state in, requests out).
file(GLOB PLAB_UI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plab_ui STATIC ${PLAB_UI_SOURCES})
target_link_libraries(plab_ui PUBLIC plab_core plab_io plab::imgui PRIVATE nlohmann_json::nlohmann_json fmt::fmt)  # json, fmt: the layout file (layout.h)
target_include_directories(plab_ui PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_compile_options(plab_ui PRIVATE ${PLAB_WARNINGS})
