# libFuzzer targets (issue 15; tests/fuzz/README.md). Configured by the top-level CMakeLists only
# with PLAB_FUZZ=ON, which the `fuzz` preset sets together with clang and PLAB_BUILD_TESTS=OFF;
# scripts/fuzz builds the `plab_fuzzers` target and runs each for a while on a copy of its corpus.
#
# plab_core and plab_io get coverage + ASan + UBSan instrumentation (-fsanitize=fuzzer-no-link,...);
# the fuzz executables link libFuzzer's main. shader_source.cpp is compiled straight into its
# target: it is plain file code, but linking plab_gl would pull glad and GL in.
# System libraries (OpenImageIO, libpng, OpenEXR, libtiff, ...) are not instrumented: their code
# gives libFuzzer no coverage feedback and ASan sees only their heap calls.
#
# Not fuzzed yet: mesh files (plab does not load any; meshes are generated, core/mesh.h). When a
# mesh reader lands, add fuzz_mesh_bytes here with a corpus under corpus/fuzz_mesh_bytes.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PLAB_FUZZ needs clang's libFuzzer: configure with `cmake --preset fuzz`")
endif()

set(PLAB_FUZZ_SANITIZERS address,undefined)
set(PLAB_FUZZ_COMPILE_OPTIONS -fsanitize=fuzzer-no-link,${PLAB_FUZZ_SANITIZERS}
    -fno-sanitize-recover=all -fno-omit-frame-pointer)
foreach(lib plab_core plab_io)
  target_compile_options(${lib} PRIVATE ${PLAB_FUZZ_COMPILE_OPTIONS})
endforeach()

add_custom_target(plab_fuzzers)
function(plab_fuzzer name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_compile_options(${name} PRIVATE ${PLAB_FUZZ_COMPILE_OPTIONS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,${PLAB_FUZZ_SANITIZERS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(plab_fuzzers ${name})
endfunction()

plab_fuzzer(fuzz_preset_text)
target_link_libraries(fuzz_preset_text PRIVATE plab_io plab_core)
plab_fuzzer(fuzz_preset_roundtrip)
target_link_libraries(fuzz_preset_roundtrip PRIVATE plab_io plab_core)
plab_fuzzer(fuzz_image_bytes)
target_link_libraries(fuzz_image_bytes PRIVATE plab_io plab_core plab::oiio)
plab_fuzzer(fuzz_shader_include ${PROJECT_SOURCE_DIR}/app/gl/shader_source.cpp)
target_link_libraries(fuzz_shader_include PRIVATE plab_core fmt::fmt)
