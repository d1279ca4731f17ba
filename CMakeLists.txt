cmake_minimum_required(VERSION 3.25)
project(revsph VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS ON) # native __int128 in <type_traits> and <limits>

# Deterministic floating point is part of the product (docs/foundations.md, invariant 6):
# no contraction into FMA, never -ffast-math.
add_compile_options(-ffp-contract=off -fno-fast-math -Wall -Wextra)
set(CMAKE_CXX_FLAGS_RELEASE "-O3")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(doctest REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

# The embedded default scene: the coarse dam break, compiled into the binary
# so `revsph run` works without any file.
file(READ ${CMAKE_SOURCE_DIR}/cases/dam_break_coarse.toml REVSPH_DEFAULT_SCENE)
configure_file(src/default_scene.cpp.in ${CMAKE_BINARY_DIR}/generated/default_scene.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/cases/dam_break_coarse.toml)
# The golden hashes `revsph verify` checks a build against.
file(READ ${CMAKE_SOURCE_DIR}/tests/golden_hashes.txt REVSPH_GOLDEN_HASHES)
configure_file(src/verify/golden_hashes.cpp.in ${CMAKE_BINARY_DIR}/generated/golden_hashes.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/golden_hashes.txt)

execute_process(COMMAND git -C ${CMAKE_SOURCE_DIR} rev-parse --short HEAD
                OUTPUT_VARIABLE REVSPH_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT REVSPH_GIT_COMMIT)
  set(REVSPH_GIT_COMMIT "unknown")
endif()

add_library(revsph_core
  src/lattice.cpp
  src/names.cpp
  src/scene.cpp
  src/scene_values.cpp
  src/setup.cpp
  src/footprint.cpp
  src/engine.cpp
  src/engine_2d.cpp
  src/engine_3d.cpp
  src/json.cpp
  src/integrator.cpp
  src/io/snapshot.cpp
  src/io/picture.cpp
  src/io/output.cpp
  src/verify/verify_cases.cpp
  ${CMAKE_BINARY_DIR}/generated/default_scene.cpp
  ${CMAKE_BINARY_DIR}/generated/golden_hashes.cpp)
target_include_directories(revsph_core PUBLIC include)
target_compile_definitions(revsph_core PUBLIC
  REVSPH_VERSION="${PROJECT_VERSION}" REVSPH_GIT_COMMIT="${REVSPH_GIT_COMMIT}")
find_package(ZLIB REQUIRED)
target_include_directories(revsph_core PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(revsph_core PUBLIC Eigen3::Eigen Boost::boost tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX
                      ${HDF5_C_LIBRARIES} ZLIB::ZLIB)

add_executable(revsph src/cli/main.cpp src/cli/commands.cpp src/cli/run_context.cpp src/cli/progress.cpp
               src/cli/verify_command.cpp)
target_link_libraries(revsph PRIVATE revsph_core CLI11::CLI11)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
