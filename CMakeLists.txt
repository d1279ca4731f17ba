cmake_minimum_required(VERSION 3.25)
project(revsph VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS ON) # native __int128 in <type_traits> and <limits>
# The static libraries also go into the Python module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Deterministic floating point is part of the product (docs/foundations.md, invariant 6):
# no contraction into FMA, never -ffast-math. The flags are options only so
# that tools/verify_builds.sh can show `revsph verify` failing without them.
set(REVSPH_FLOATING_POINT_FLAGS "-ffp-contract=off -fno-fast-math" CACHE STRING
    "floating-point flags; anything but the default breaks the same-bits promise")
set(REVSPH_OPTIMIZATION "-O3" CACHE STRING "optimisation flags of the Release build (verify passes at -O0 to -O3)")
separate_arguments(revsph_floating_point_flags UNIX_COMMAND "${REVSPH_FLOATING_POINT_FLAGS}")
# The program never reads errno after a math call. Without that promise a
# square root carries a branch for negative arguments and its loops cannot
# vectorise; no value changes (IEEE square roots are correctly rounded).
add_compile_options(${revsph_floating_point_flags} -fno-math-errno -Wall -Wextra)
set(CMAKE_CXX_FLAGS_RELEASE "${REVSPH_OPTIMIZATION}")
# OFF: the engine and revsph_verify only, without HDF5, zlib and the CLI
# (for a platform that lacks them; tools/verify_builds.sh cross-builds the same set).
option(REVSPH_WITH_IO "build the snapshot and picture writers, the revsph CLI and the tests" ON)
option(REVSPH_PYTHON "build the Python module (pybind11) into build/python/revsph" ON)
# ON: `mpirun -n K build/revsph ...` splits the pair loops over K ranks with
# the same bits as one rank (docs/parallel.md); the binary still runs alone.
option(REVSPH_MPI "build with MPI (Open MPI) for runs on several ranks" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
if(REVSPH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()
if(REVSPH_WITH_IO)
  find_package(HDF5 REQUIRED COMPONENTS C)
  find_package(CLI11 REQUIRED)
  find_package(doctest REQUIRED)
  find_package(ZLIB REQUIRED)
endif()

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

# The engine: scene reading, setup, the stepper, diagnostics, verify cases.
add_library(revsph_engine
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
  src/ranks.cpp
  src/verify/verify_cases.cpp
  ${CMAKE_BINARY_DIR}/generated/default_scene.cpp
  ${CMAKE_BINARY_DIR}/generated/golden_hashes.cpp)
target_include_directories(revsph_engine PUBLIC include)
target_compile_definitions(revsph_engine PUBLIC
  REVSPH_VERSION="${PROJECT_VERSION}" REVSPH_GIT_COMMIT="${REVSPH_GIT_COMMIT}")
target_link_libraries(revsph_engine PUBLIC Eigen3::Eigen Boost::boost tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX)
if(REVSPH_MPI)
  target_link_libraries(revsph_engine PUBLIC MPI::MPI_CXX)
  set_source_files_properties(src/ranks.cpp PROPERTIES COMPILE_DEFINITIONS REVSPH_WITH_MPI)
endif()

# The canonical runs against the golden hashes, without the CLI's dependencies.
add_executable(revsph_verify src/cli/verify_main.cpp src/cli/verify_command.cpp)
target_link_libraries(revsph_verify PRIVATE revsph_engine)

if(REVSPH_WITH_IO)
  # Snapshots, pictures and the run's output folder.
  add_library(revsph_core src/io/snapshot.cpp src/io/picture.cpp src/io/output.cpp)
  target_include_directories(revsph_core PRIVATE ${HDF5_INCLUDE_DIRS})
  target_link_libraries(revsph_core PUBLIC revsph_engine ${HDF5_C_LIBRARIES} ZLIB::ZLIB)

  # The commands, shared by the revsph program and the Python module.
  add_library(revsph_cli src/cli/commands.cpp src/cli/run_context.cpp src/cli/progress.cpp src/cli/summaries.cpp
              src/cli/verify_command.cpp)
  target_link_libraries(revsph_cli PUBLIC revsph_core)
  add_executable(revsph src/cli/main.cpp)
  target_link_libraries(revsph PRIVATE revsph_cli CLI11::CLI11)
endif()

if(REVSPH_WITH_IO AND REVSPH_PYTHON)
  # The Python package: the compiled module and python/revsph's files, laid
  # out in build/python/revsph so that PYTHONPATH=build/python imports it.
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_revsph MODULE src/python/module.cpp)
  target_link_libraries(_revsph PRIVATE revsph_cli)
  set(revsph_python_package ${CMAKE_BINARY_DIR}/python/revsph)
  set_target_properties(_revsph PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${revsph_python_package})
  file(GLOB revsph_python_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/python/revsph/*.py)
  # Each file copied whenever it changes (building _revsph brings them up to date).
  set(revsph_python_copies)
  foreach(source ${revsph_python_sources})
    get_filename_component(name ${source} NAME)
    add_custom_command(OUTPUT ${revsph_python_package}/${name}
                       COMMAND ${CMAKE_COMMAND} -E copy ${source} ${revsph_python_package}/${name}
                       DEPENDS ${source})
    list(APPEND revsph_python_copies ${revsph_python_package}/${name})
  endforeach()
  add_custom_target(revsph_python_files ALL DEPENDS ${revsph_python_copies})
  add_dependencies(_revsph revsph_python_files)
  set(REVSPH_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages" CACHE STRING
      "where cmake --install puts the revsph package, relative to the install prefix")
  install(TARGETS _revsph LIBRARY DESTINATION ${REVSPH_PYTHON_INSTALL_DIR}/revsph)
  install(FILES ${revsph_python_sources} DESTINATION ${REVSPH_PYTHON_INSTALL_DIR}/revsph)
  install(TARGETS revsph revsph_verify RUNTIME DESTINATION bin)
endif()

include(CTest)
if(BUILD_TESTING AND REVSPH_WITH_IO)
  add_subdirectory(tests)
endif()
