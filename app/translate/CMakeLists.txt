# plab_translate: shader compilers as libraries, no GL. GLSL (Vulkan flavour) to SPIR-V through
# glslang, SPIR-V to HLSL, MSL and GLSL ES through SPIRV-Cross, SPIR-V reflection, and glslang's
# front ends as checks (GLSL ES, HLSL); the export formats over gl/shader_export.h. Links gl (its
# exporter only: no GL calls), core and those packages.
# glslang-dev; its SPIRV target names spirv-tools' targets, which it does not find itself.
find_package(SPIRV-Tools-opt REQUIRED CONFIG)
find_package(SPIRV-Tools-link REQUIRED CONFIG)
find_package(glslang REQUIRED CONFIG)
find_package(spirv_cross_core REQUIRED CONFIG)   # libspirv-cross-c-shared-dev (static C++ libraries)
find_package(spirv_cross_glsl REQUIRED CONFIG)
find_package(spirv_cross_hlsl REQUIRED CONFIG)
find_package(spirv_cross_msl REQUIRED CONFIG)
file(GLOB PLAB_TRANSLATE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(plab_translate STATIC ${PLAB_TRANSLATE_SOURCES})
target_link_libraries(plab_translate
  PUBLIC plab_gl plab_core nlohmann_json::nlohmann_json
  PRIVATE glslang::glslang glslang::SPIRV glslang::glslang-default-resource-limits
          spirv-cross-glsl spirv-cross-hlsl spirv-cross-msl spirv-cross-core fmt::fmt)
target_compile_options(plab_translate PRIVATE ${PLAB_WARNINGS})
