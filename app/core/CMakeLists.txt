# plab_core: the pure core. GLM + the standard library only: no GL, no files, no JSON.
# It compiles the shared technique source in shaders/techniques/ as C++ (the CPU twins); the
# shaders folder is public because core/technique_params.h compiles techniques/params.glsl, the
# parameter struct GLSL and C++ share.
file(GLOB PLAB_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plab_core STATIC ${PLAB_CORE_SOURCES})
target_include_directories(plab_core PUBLIC ${PROJECT_SOURCE_DIR}/app ${PROJECT_SOURCE_DIR}/shaders)
target_link_libraries(plab_core PUBLIC glm::glm)
# -Werror=double-promotion holds the shared GLSL's rule that float literals carry `f`: compiled as
# C++, `0.5 * x` promotes x to double and fails the build (tests/core/technique_table_test.cpp also scans
# the shared source for unsuffixed literals, which `return 0.5;` would slip past the compiler).
# GCC's warning is the one the project builds with; clang's (the fuzz preset) also flags every
# float passed to a double parameter in the double-precision core code, so it is GCC's check only.
target_compile_options(plab_core PRIVATE ${PLAB_WARNINGS}
                       $<$<CXX_COMPILER_ID:GNU>:-Wdouble-promotion -Werror=double-promotion>)
target_compile_definitions(plab_core PUBLIC GLM_FORCE_CTOR_INIT)
