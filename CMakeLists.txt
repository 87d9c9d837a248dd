cmake_minimum_required(VERSION 3.25)
project(granudiff VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(GRANUDIFF_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRANUDIFF_WERROR "Treat compiler warnings as errors (ON in CI: .ci/run)" OFF)
# The instruction set: "native" (the default) targets the machine that builds (a user's cluster
# build: AVX2/FMA or AVX-512 where the CPU has them); "portable" the x86-64 baseline, for a
# binary that runs on any x86-64 machine (README "Build"). Results agree to rounding, not bits.
set(GRANUDIFF_TARGET "native" CACHE STRING "Instruction set: native or portable")
set_property(CACHE GRANUDIFF_TARGET PROPERTY STRINGS native portable)
if(NOT GRANUDIFF_TARGET MATCHES "^(native|portable)$")
  message(FATAL_ERROR "GRANUDIFF_TARGET = '${GRANUDIFF_TARGET}': allowed are native and portable")
endif()

add_compile_options(-Wall -Wextra)
# No errno from the math functions (nothing reads it): sqrt is then one instruction with no
# check and call behind it. Rounding unchanged.
add_compile_options(-fno-math-errno)
if(GRANUDIFF_WERROR)
  add_compile_options(-Werror)
endif()
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
endif()
if(GRANUDIFF_TARGET STREQUAL "native")
  add_compile_options(-march=native)
  if(GRANUDIFF_WERROR AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    # GCC 12's AVX-512 headers initialise a register by itself (`__m256d __Y = __Y;`, GCC bug
    # 105593, fixed in 13), which -Wmaybe-uninitialized (Release) and -Wuninitialized (the
    # sanitizer build at -O1) report wherever Eigen inlines them on an AVX-512 machine: those
    # two warnings stay warnings there.
    add_compile_options(-Wno-error=maybe-uninitialized -Wno-error=uninitialized)
  endif()
endif()
if(GRANUDIFF_SANITIZE)
  # Debug (-g, assertions on) at -O1: Eigen at -O0 is ~400x slower than Release, too slow for
  # the suite; -O1 keeps sanitizer reports exact.
  add_compile_options(-O1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# SUNDIALS 6.x only: the ARKODE adapter uses the ERKStep API (ERKStepSetErrHandlerFn is gone in 7.0).
find_package(SUNDIALS 6.4...<7 COMPONENTS arkode nvecserial nvecmanyvector)
if(NOT SUNDIALS_FOUND)
  message(FATAL_ERROR "granudiff needs SUNDIALS 6.x (6.4 or later, below 7.0; Debian 12: "
    "libsundials-dev 6.4): the ARKODE adapter (integrators/arkode/) uses the ERKStep API, which "
    "SUNDIALS 7 replaced. Found: ${SUNDIALS_CONSIDERED_VERSIONS}")
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Catch2 2 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
# Threads: the team of src/core/thread_team.hpp runs the threaded loops (README "Threads");
# OpenMP gives the `omp simd` loops and OMP_NUM_THREADS.
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)

# Provenance written into every output file: the git revision of the build (not of the
# configure), from a header that scripts/git_revision.cmake rewrites at every build when the
# revision changed.
set(GRANUDIFF_REVISION_HEADER ${CMAKE_BINARY_DIR}/generated/git_revision.h)
add_custom_target(granudiff_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${GRANUDIFF_REVISION_HEADER}
          -P ${CMAKE_SOURCE_DIR}/scripts/git_revision.cmake
  BYPRODUCTS ${GRANUDIFF_REVISION_HEADER}
  COMMENT "git revision" VERBATIM)

# Every source of the library, by folder: a new file pair needs no edit here.
file(GLOB_RECURSE granudiff_sources CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/src/*.cpp ${CMAKE_SOURCE_DIR}/models/*.cpp ${CMAKE_SOURCE_DIR}/integrators/*.cpp)
list(FILTER granudiff_sources EXCLUDE REGEX "/src/cli/")
# OBJECT: every object file is linked, so the keys, sections and file descriptions that the
# observers register at static initialisation (src/scene/reader.hpp: Key) are always present.
add_library(granudiff_core OBJECT ${granudiff_sources})
if(GRANUDIFF_SANITIZE AND GRANUDIFF_WERROR)
  # GCC 12 at -O1 with ASan reports -Wmaybe-uninitialized inside libstdc++'s <regex>
  # (std::function in regex_automaton.h): in the system headers' inlined code, not ours, so in
  # the files that use std::regex it stays a warning (tests/CMakeLists.txt: Catch2's main).
  set_source_files_properties(src/protocols/tile.cpp PROPERTIES COMPILE_OPTIONS
                              -Wno-error=maybe-uninitialized)
endif()
target_include_directories(granudiff_core PUBLIC ${CMAKE_SOURCE_DIR} ${RANDOM123_INCLUDE_DIR})
# Only version.cpp sees the provenance, so a new revision recompiles one file.
add_dependencies(granudiff_core granudiff_revision)
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/core/version.cpp PROPERTIES
  INCLUDE_DIRECTORIES ${CMAKE_BINARY_DIR}/generated
  COMPILE_DEFINITIONS
  "GRANUDIFF_VERSION=\"${PROJECT_VERSION}\";SUNDIALS_VERSION_STRING=\"${SUNDIALS_VERSION}\";GRANUDIFF_BUILD_TARGET=\"${GRANUDIFF_TARGET}\"")
target_link_libraries(granudiff_core PUBLIC
  Eigen3::Eigen tomlplusplus::tomlplusplus hdf5::hdf5 GSL::gsl OpenMP::OpenMP_CXX Threads::Threads)
# Only integrators/arkode/ includes SUNDIALS headers.
target_link_libraries(granudiff_core PRIVATE
  SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::nvecmanyvector)

add_executable(granudiff src/cli/main.cpp)
target_link_libraries(granudiff PRIVATE granudiff_core CLI11::CLI11)

# The memory bandwidth of the machine, for the limit of the kernel (studies/bench/PROFILE.md).
add_executable(bandwidth studies/bench/bandwidth.cpp)
target_link_libraries(bandwidth PRIVATE OpenMP::OpenMP_CXX)
# What data crossing between two cores costs, for the two-thread limit (the same PROFILE.md).
add_executable(core_latency studies/bench/core_latency.cpp)
target_link_libraries(core_latency PRIVATE granudiff_core OpenMP::OpenMP_CXX Threads::Threads)
# What the pair loop's gathers cost by themselves, in two layouts (the same PROFILE.md).
add_executable(gather_layout studies/bench/gather_layout.cpp)
target_link_libraries(gather_layout PRIVATE hdf5::hdf5)

# cmake --install build --prefix P: the binary into P/bin and, once there are any, the plotting
# scripts of studies/plots/ into P/share/granudiff/plots.
include(GNUInstallDirs)
install(TARGETS granudiff RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# OPTIONAL: checked at install time, so a studies/plots/ added later needs no reconfiguration.
install(DIRECTORY ${CMAKE_SOURCE_DIR}/studies/plots/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/granudiff/plots
        OPTIONAL USE_SOURCE_PERMISSIONS FILES_MATCHING PATTERN "*.py")
# The Python package (python/granudiff, README "Python package") into
# P/lib/python3.X/dist-packages, X of /usr/bin/python3: on Debian's sys.path for P = /usr and
# P = /usr/local; another P needs PYTHONPATH=P/lib/python3.X/dist-packages.
execute_process(COMMAND /usr/bin/python3 -c "import sys; print('%d.%d' % sys.version_info[:2])"
                OUTPUT_VARIABLE GRANUDIFF_PYTHON_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT GRANUDIFF_PYTHON_VERSION)
  set(GRANUDIFF_PYTHON_VERSION 3)
endif()
set(GRANUDIFF_PYTHON_INSTALL_DIR "lib/python${GRANUDIFF_PYTHON_VERSION}/dist-packages"
    CACHE STRING "Where cmake --install puts the granudiff Python package, relative to the prefix")
install(DIRECTORY ${CMAKE_SOURCE_DIR}/python/granudiff DESTINATION ${GRANUDIFF_PYTHON_INSTALL_DIR}
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)

enable_testing()
add_subdirectory(tests)
