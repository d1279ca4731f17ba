add_executable(revsph_tests
  test_main.cpp
  test_lattice.cpp
  test_pair_loop.cpp
  test_kernels.cpp
  test_scene.cpp
  test_reversibility.cpp
  test_conservation.cpp
  test_snapshot.cpp
  test_fuzz.cpp
  test_atmosphere.cpp
  test_acoustic.cpp
  test_stability.cpp
  test_methods.cpp
  test_golden.cpp
  test_information_buffer.cpp
  test_dissipation.cpp
  test_particle_scale_damping.cpp
  test_footprint.cpp
  test_exact_sum.cpp)
target_link_libraries(revsph_tests PRIVATE revsph_core doctest::doctest)
target_include_directories(revsph_tests PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(revsph_tests PRIVATE REVSPH_CASES_DIR="${CMAKE_SOURCE_DIR}/cases"
                                         REVSPH_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# One ctest entry per doctest suite, so ctest's summary shows what failed and
# the two cores run suites side by side.
foreach(suite lattice kernels scene footprint reversibility conservation snapshot fuzz atmosphere acoustic stability methods golden information_buffer dissipation)
  add_test(NAME ${suite} COMMAND revsph_tests --test-suite=${suite})
  # ctest -j 2 runs two suites at once: one thread each, no oversubscription.
  # The thread-count test sets 1 and 2 threads itself.
  set_tests_properties(${suite} PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)
endforeach()

add_test(NAME cli_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.sh $<TARGET_FILE:revsph> ${CMAKE_SOURCE_DIR}/cases)
add_test(NAME cli_roundtrip_and_threads COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_roundtrip.sh $<TARGET_FILE:revsph> ${CMAKE_SOURCE_DIR}/cases)
add_test(NAME cli_output_restart_signals COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_output.sh $<TARGET_FILE:revsph> ${CMAKE_SOURCE_DIR}/cases)
add_test(NAME cli_atmosphere COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_atmosphere.sh $<TARGET_FILE:revsph> ${CMAKE_SOURCE_DIR}/cases)
add_test(NAME cli_stability COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_stability.sh $<TARGET_FILE:revsph> ${CMAKE_SOURCE_DIR}/cases)
# The linear reference of the mountain-wave figures (docs/mountain-waves.md):
# free-mode dispersion, steady flux against its closed form, the
# initial-value flux settling at the steady one.
add_test(NAME linear_theory COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/linear_transient.py --self-check)
# The nonlinear reference (docs/long_model.md): Long's model against Queney's solution as
# h_m -> 0, the overturning threshold, the boundary condition on the terrain, Long's equation,
# the flux's constancy and series, and two controls that must fail.
add_test(NAME long_model COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/long_model.py --self-check)
# The grid model of the nonlinear start-up (docs/mountain-waves.md): at h_m = 1 m its w after 2 h
# follows linear_transient's; at N h_m/U = 0.3 it must not (the control).
add_test(NAME nonlinear_grid_model COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/nonlinear_transient.py --self-check)
# The w metric itself: exact linear w on displaced particle layers scores
# exactly when the linear w is taken at the particles (docs/mountain-waves.md, section 3);
# the Long forms score as the hydrostatic one as h_m -> 0, and not at N h_m/U = 0.3.
add_test(NAME mountain_wave_metrics COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/mountain_waves.py --self-check)
add_test(NAME no_platform_math COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/no_platform_math.sh ${CMAKE_SOURCE_DIR})
# The same bits from another compiler and another CPU architecture: the
# engine built with clang++ -O2, and cross-built for aarch64 and run under
# qemu-user, each through `verify` (tools/verify_builds.sh; other variants,
# including the broken-flags controls, are run from there by hand).
add_test(NAME verify_clang COMMAND bash ${CMAKE_SOURCE_DIR}/tools/verify_builds.sh clang-O2)
add_test(NAME verify_aarch64 COMMAND bash ${CMAKE_SOURCE_DIR}/tools/verify_builds.sh aarch64)
set_tests_properties(verify_clang verify_aarch64 PROPERTIES ENVIRONMENT REVSPH_VERIFY_BUILDS=${CMAKE_BINARY_DIR}/verify-builds)
if(TARGET _revsph)
  # The Python interface, through pytest.
  add_test(NAME python COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;REVSPH_CLI=$<TARGET_FILE:revsph>;REVSPH_CASES=${CMAKE_SOURCE_DIR}/cases;OMP_NUM_THREADS=1")
endif()
add_test(NAME cli_verify COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_verify.sh $<TARGET_FILE:revsph> ${CMAKE_SOURCE_DIR}/cases)
add_test(NAME cli_bad_days COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_days.sh $<TARGET_FILE:revsph> ${CMAKE_SOURCE_DIR}/cases)
add_test(NAME cli_dissipation COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_dissipation.sh $<TARGET_FILE:revsph> ${CMAKE_SOURCE_DIR}/cases)
# Several ranks, the bits of one (skipped, with the reason, in a build without MPI).
add_test(NAME cli_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_mpi.sh $<TARGET_FILE:revsph> ${CMAKE_SOURCE_DIR}/cases)
set_tests_properties(cli_mpi PROPERTIES SKIP_RETURN_CODE 77)

# The accuracy of include/revsph/portable_math.hpp against MPFR at 200 bits:
# its own executable (it links MPFR), about 20 s on one core.
find_library(MPFR_LIBRARY mpfr)
find_library(GMP_LIBRARY gmp)
find_path(MPFR_INCLUDE_DIR mpfr.h)
if(MPFR_LIBRARY AND GMP_LIBRARY AND MPFR_INCLUDE_DIR)
  add_executable(math_accuracy math_accuracy.cpp)
  target_include_directories(math_accuracy PRIVATE ${CMAKE_SOURCE_DIR}/include ${MPFR_INCLUDE_DIR})
  target_link_libraries(math_accuracy PRIVATE ${MPFR_LIBRARY} ${GMP_LIBRARY})
  add_test(NAME math_accuracy COMMAND math_accuracy)
else()
  message(FATAL_ERROR "MPFR or GMP not found (Debian: libmpfr-dev, libgmp-dev; tools/install-deps.sh installs them): the math accuracy test needs them")
endif()

# The longest tests first (ctest -j starts higher costs first, also in a
# fresh build with no timing history), so they run beside the short ones.
set_tests_properties(verify_aarch64 PROPERTIES COST 1000)
# The MPI checks run alone: 3 and 4 ranks on 2 cores wait on each other at
# every exchange, and beside another test each wait is a lost time slice
# (95 s alone, 280-370 s beside the other tests).
set_tests_properties(cli_mpi PROPERTIES COST 900 RUN_SERIAL TRUE)
set_tests_properties(verify_clang PROPERTIES COST 800)

# ctest -j 2 runs two tests at once on the 2 cores, most of them with 2
# OpenMP threads: threads that wait at a barrier sleep instead of spinning,
# so a thread whose partner lost its core does not burn the other test's
# time (the aarch64 verify under qemu beside one busy process: 116 s
# instead of 187 s). The results do not depend on it.
get_property(revsph_all_tests DIRECTORY PROPERTY TESTS)
set_property(TEST ${revsph_all_tests} APPEND PROPERTY ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
