# plab_measure: the bench's measuring, shared by `plab bench` and the editor's accuracy panel: the
# sweep, frame timing and the per-pixel error against the exact hit. Over gl and core only.
file(GLOB PLAB_MEASURE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plab_measure STATIC ${PLAB_MEASURE_SOURCES})
target_link_libraries(plab_measure PUBLIC plab_gl plab_core)
target_compile_options(plab_measure PRIVATE ${PLAB_WARNINGS})
