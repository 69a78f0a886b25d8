# Test tiers (docs/design.md "Code habits"): pure core (no context, fast), io (files), gl (an
# OSMesa context on llvmpipe), cli (the plab binary end to end: replay, exit codes). Each tier is
# one GoogleTest executable over the *_test.cpp files of its folder, so adding a test needs no
# edit here.
find_package(GTest REQUIRED)

function(plab_test_tier tier)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${tier}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(plab_${tier}_tests ${sources})
  target_link_libraries(plab_${tier}_tests PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_options(plab_${tier}_tests PRIVATE ${PLAB_WARNINGS} -Wno-conversion)
  target_compile_definitions(plab_${tier}_tests PRIVATE
    PLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PLAB_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output")
  target_include_directories(plab_${tier}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${tier})
  # One CTest test per GoogleTest suite (tests/discover_suites.cmake says why), listed after each link;
  # each runs with XDG_CONFIG_HOME in the build, never the user's configuration (the editor's layout).
  set(suites ${CMAKE_CURRENT_BINARY_DIR}/plab_${tier}_suites.cmake)
  add_custom_command(TARGET plab_${tier}_tests POST_BUILD
    COMMAND ${CMAKE_COMMAND} -D TEST_EXE=$<TARGET_FILE:plab_${tier}_tests> -D TIER=${tier} -D OUT=${suites}
            -D WORKDIR=${CMAKE_CURRENT_BINARY_DIR} -D ENVIRONMENT=XDG_CONFIG_HOME=${CMAKE_BINARY_DIR}/test-output/config/ctest
            -P ${CMAKE_CURRENT_SOURCE_DIR}/discover_suites.cmake
    VERBATIM)
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${suites})
endfunction()

plab_test_tier(core plab_core)
plab_test_tier(io plab_io plab_core plab::oiio nlohmann_json::nlohmann_json)
plab_test_tier(gl plab_measure plab_gl plab_platform plab_io plab_core)
plab_test_tier(cli plab_translate plab_measure plab_platform plab_gl plab_io plab_core)  # platform: frame trials run the binary; measure: the sweep; translate: the export formats in-process
if(TARGET plab_cli_tests)
  add_dependencies(plab_cli_tests plab)
  target_link_libraries(plab_cli_tests PRIVATE nlohmann_json::nlohmann_json pugixml::pugixml)
  target_compile_definitions(plab_cli_tests PRIVATE PLAB_EXE="$<TARGET_FILE:plab>")
endif()
plab_test_tier(gui plab_editor plab_ui plab_platform plab_io plab_core)  # editor: its parts without a window (document_test)
if(TARGET plab_gui_tests)
  add_dependencies(plab_gui_tests plab)
  target_compile_definitions(plab_gui_tests PRIVATE PLAB_EXE="$<TARGET_FILE:plab>")
endif()

# Micro-benchmarks (measure, never assert): build cost and memory of the technique structures.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(plab_structures_bench bench/structures_bench.cpp)
  target_link_libraries(plab_structures_bench PRIVATE plab_core benchmark::benchmark)
  target_compile_options(plab_structures_bench PRIVATE ${PLAB_WARNINGS})
endif()
# Cost of each effect, with and without, frames alternating (measures, never asserts).
add_executable(plab_effects_bench bench/effects_bench.cpp)
target_link_libraries(plab_effects_bench PRIVATE plab_gl plab_platform plab_core)
target_compile_options(plab_effects_bench PRIVATE ${PLAB_WARNINGS})
target_compile_definitions(plab_effects_bench PRIVATE PLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Real texture sets (scripts/fetch-textures: four normal maps with the height in alpha from Debian's
# ufoai-textures, with a preset each), fetched by CTest before the suites that read them; the
# download is kept in build/downloads/, so later runs fetch nothing.
set(PLAB_TEXTURE_SETS_DIR ${CMAKE_BINARY_DIR}/textures/ufoai)
add_test(NAME textures.Fetch COMMAND ${PROJECT_SOURCE_DIR}/scripts/fetch-textures ${PLAB_TEXTURE_SETS_DIR})
set_tests_properties(textures.Fetch PROPERTIES FIXTURES_SETUP texture_sets LABELS textures)
if(TARGET plab_gl_tests)
  target_compile_definitions(plab_gl_tests PRIVATE PLAB_TEXTURE_SETS_DIR="${PLAB_TEXTURE_SETS_DIR}")
endif()
# The GPU/twin agreement again through EGL (no window; llvmpipe here, a GPU's driver where there is one).
if(TARGET plab_gl_tests)
  add_test(NAME gl.TwinOnEgl COMMAND plab_gl_tests --gtest_filter=Techniques/TwinAgreement.*:ParamsBlock.*:HeadlessContext.*)
  set_tests_properties(gl.TwinOnEgl PROPERTIES ENVIRONMENT PLAB_GL=egl LABELS gl)
endif()
# Included after the suites' lists (the order of TEST_INCLUDE_FILES), so the suites exist.
set(texture_suites ${CMAKE_CURRENT_BINARY_DIR}/plab_texture_suites.cmake)
file(WRITE ${texture_suites}
  "set_tests_properties(gl.ConservativeGpu PROPERTIES FIXTURES_REQUIRED texture_sets)\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${texture_suites})
