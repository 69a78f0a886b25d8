# plab: the executable. Commands wire core, io, gl and platform; nothing below depends on this.
file(GLOB PLAB_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(plab ${PLAB_CLI_SOURCES})
target_link_libraries(plab PRIVATE plab_editor plab_ui plab_platform plab_measure plab_translate plab_gl plab_io plab_core CLI11::CLI11 fmt::fmt pugixml::pugixml
                                   nlohmann_json::nlohmann_json)
target_compile_options(plab PRIVATE ${PLAB_WARNINGS})
target_compile_definitions(plab PRIVATE PLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                        PLAB_BINARY_DIR="${PROJECT_BINARY_DIR}")
