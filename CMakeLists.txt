# Parallax Lab: top-level build. One target per layer (see README "Architecture"):
#   plab_core (GLM + std) <- plab_io (OpenImageIO, nlohmann-json) <- plab_gl (glad) <- plab_platform
#   (OSMesa, GLFW) <- plab (CLI11). Linking enforces the direction: core never sees GL or files.
cmake_minimum_required(VERSION 3.25)
project(ParallaxLab VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(PLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PLAB_BUILD_TESTS "Build the test suite" ON)
option(PLAB_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; the fuzz preset, scripts/fuzz)" OFF)

set(PLAB_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(PLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/third_party/cmake)
# Header-only and plain libraries, found here so every layer sees their targets.
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(pugixml REQUIRED)  # replay --junit: plab (cli) only
find_package(Threads REQUIRED)
find_package(assimp 5 REQUIRED)  # mesh files (glTF 2.0, OBJ, FBX): plab_io only
add_subdirectory(third_party)
add_subdirectory(app)

if(PLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PLAB_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
