# plab_io: files. Presets (nlohmann-json), images (OpenImageIO) and mesh files (Assimp) to and from
# core types.
file(GLOB PLAB_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plab_io STATIC ${PLAB_IO_SOURCES})
target_link_libraries(plab_io PUBLIC plab_core PRIVATE plab::oiio plab::fontconfig assimp::assimp nlohmann_json::nlohmann_json fmt::fmt)
target_compile_options(plab_io PRIVATE ${PLAB_WARNINGS})
