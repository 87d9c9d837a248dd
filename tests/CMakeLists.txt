# One executable per tests/test_*.cpp (so that each can be built and run alone), sharing one
# Catch2 main. CTest sees every TEST_CASE through catch_discover_tests.
include(Catch)
add_library(catch_main OBJECT test_main.cpp)
target_link_libraries(catch_main PUBLIC Catch2::Catch2)
if(GRANUDIFF_SANITIZE AND GRANUDIFF_WERROR)
  # libstdc++'s <regex> under GCC 12, -O1 and ASan, instantiated by Catch2's main: see
  # GRANUDIFF_WERROR in ../CMakeLists.txt.
  target_compile_options(catch_main PRIVATE -Wno-error=maybe-uninitialized)
endif()

file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
list(REMOVE_ITEM test_sources ${CMAKE_CURRENT_SOURCE_DIR}/test_main.cpp)
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source} $<TARGET_OBJECTS:catch_main>)
  target_link_libraries(${name} PRIVATE granudiff_core Catch2::Catch2 GSL::gsl)
  target_compile_definitions(${name} PRIVATE GRANUDIFF_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  # --warn NoAssertions: a test case that asserts nothing fails (it could not have failed).
  # OMP_WAIT_POLICY=passive: ctest -j runs tests side by side, more threads than cores, where
  # spinning waits stall (README "Threads"); the results do not depend on it.
  catch_discover_tests(${name} TEST_PREFIX "${name}: " EXTRA_ARGS --warn NoAssertions
                       PROPERTIES TIMEOUT 600 ENVIRONMENT OMP_WAIT_POLICY=passive)
endforeach()
# The team's spinning waits too (the suite above runs it passive: every wait asleep).
add_test(NAME "test_thread_team: spinning waits" COMMAND test_thread_team --warn NoAssertions)
set_tests_properties("test_thread_team: spinning waits" PROPERTIES TIMEOUT 600
                     ENVIRONMENT OMP_WAIT_POLICY=active)
if(GRANUDIFF_SANITIZE)
  # The sanitizer build runs at -O1, where GCC contracts no product into its sum: the test's copy
  # of the first correlator loop is then not the arithmetic the Release builds had.
  target_compile_definitions(test_displacement PRIVATE GRANUDIFF_SANITIZE_BUILD)
endif()

# Command-line behaviour (exit status, messages, no partial files), driven by a shell script.
file(GLOB cli_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli_*.sh)
foreach(script ${cli_scripts})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${script} $<TARGET_FILE:granudiff> ${CMAKE_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT OMP_WAIT_POLICY=passive)
endforeach()
# The workflow tests skip (exit 77) without snakemake, and the SLURM one when not root.
set_tests_properties(cli_workflow_local cli_workflow_slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)

# The LAMMPS peer side by side (studies/peers/lammps/compare --quick --check): two-disk impacts and
# a short agitated N = 2000 run; SKIPPED (exit 77) when lmp (Debian package lammps) is missing.
# Not in the sanitizer build: there the binary runs some 20 times slower than the Release build
# whose agreement with LAMMPS the test checks (it skips, 77, where lmp is not installed).
if(NOT GRANUDIFF_SANITIZE)
  add_test(NAME peer_lammps COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/studies/peers/lammps/compare
                                    --quick --check)
  set_tests_properties(peer_lammps PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 ENVIRONMENT
                       "GRANUDIFF=$<TARGET_FILE:granudiff>;GRANUDIFF_BENCH_CACHE=${CMAKE_BINARY_DIR}/bench")
endif()

# The Python package (python/tests, pytest from Debian's python3-pytest): its readers against the
# HDF5 values of small runs made by this binary, the ensemble, the Arrhenius fit, the runner.
add_test(NAME python_package COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider
                                     ${CMAKE_SOURCE_DIR}/python/tests)
set_tests_properties(python_package PROPERTIES TIMEOUT 600 ENVIRONMENT
                     "GRANUDIFF=$<TARGET_FILE:granudiff>;PYTHONPATH=${CMAKE_SOURCE_DIR}/python;OMP_WAIT_POLICY=passive;PYTHONDONTWRITEBYTECODE=1")

# The layering of README "How the code is organised": no include from a folder to one above it
# (so no two folders include each other), counted from the sources themselves.
add_test(NAME include_layers COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/include_layers
                                     ${CMAKE_SOURCE_DIR})
