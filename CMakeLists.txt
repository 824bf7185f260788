cmake_minimum_required(VERSION 3.25)
project(mpsph VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MPSPH_NATIVE "Optimise for the build machine (-march=native)" ON)
option(MPSPH_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(MPSPH_TESTS "Build the test suite" ON)

# --- dependencies: each failure names the Debian package that provides it ---
macro(mpsph_require found what pkg)
  if(NOT ${found})
    message(FATAL_ERROR "mpsph needs ${what}: install the Debian package '${pkg}' (scripts/setup does this).")
  endif()
endmacro()

find_package(MPI COMPONENTS CXX)
mpsph_require(MPI_CXX_FOUND "MPI (Open MPI)" "libopenmpi-dev")
find_package(HDF5 COMPONENTS C)
mpsph_require(HDF5_FOUND "HDF5" "libhdf5-dev")
find_package(GSL)
mpsph_require(GSL_FOUND "GSL" "libgsl-dev")
find_package(Eigen3 3.3 NO_MODULE)
mpsph_require(Eigen3_FOUND "Eigen3" "libeigen3-dev")
find_package(OpenMP COMPONENTS CXX)
mpsph_require(OpenMP_CXX_FOUND "OpenMP (GCC's libgomp)" "libgomp1")
find_package(PkgConfig)
mpsph_require(PkgConfig_FOUND "pkg-config" "pkg-config")
pkg_check_modules(FFTW3 IMPORTED_TARGET fftw3)
mpsph_require(FFTW3_FOUND "FFTW3" "libfftw3-dev")

# -Wno-restrict: GCC 12 false positive in <string> at -O3 (GCC bug 105329).
set(MPSPH_WARNINGS -Wall -Wextra -Wpedantic -Wshadow=local -Wno-unknown-pragmas -Wno-restrict)
# -fopenmp-simd: `omp simd` reductions in the inner loops vectorise (GCC may not
# reorder a floating-point sum otherwise); the order is fixed by the build.
# -fno-math-errno: nothing reads errno after a math call, and without it
# every sqrt carries a branch to the library that stops vectorisation.
# -ffp-contract=off: GCC would otherwise fuse a*b+c into one FMA wherever
# its scheduling of each inlined copy allows, so two instantiations of one
# loop (standard and decoupled SPH) could round differently.
set(MPSPH_OPT -fopenmp-simd -fno-math-errno -ffp-contract=off)
if(MPSPH_NATIVE AND CMAKE_BUILD_TYPE STREQUAL "Release")
  list(APPEND MPSPH_OPT -march=native)
endif()
if(MPSPH_SANITIZE)
  list(APPEND MPSPH_OPT -fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Provenance baked into the binary and the snapshots' /Header: regenerated at
# every build (cmake/git_version.cmake), not only when CMake configures.
set(MPSPH_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/mpsph_git_version.hpp)
add_custom_target(mpsph_git_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${MPSPH_VERSION_HEADER}
          -P ${CMAKE_SOURCE_DIR}/cmake/git_version.cmake
  BYPRODUCTS ${MPSPH_VERSION_HEADER}
  COMMENT "" VERBATIM)

# One static library per area, sources picked up from src/<area>/ so that a new
# file needs no CMake edit. Dependencies follow architecture.md:
# core -> io/domain/tree -> gravity/sph -> cooling/starform/chemistry/feedback -> time -> sim.
function(mpsph_area name)
  cmake_parse_arguments(A "" "" "DEPS;LIBS;INCLUDES" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_library(mpsph_${name} STATIC ${srcs})
  target_include_directories(mpsph_${name} PUBLIC ${CMAKE_SOURCE_DIR}/include)
  target_compile_options(mpsph_${name} PRIVATE ${MPSPH_WARNINGS} PUBLIC ${MPSPH_OPT})
  target_include_directories(mpsph_${name} SYSTEM PUBLIC ${A_INCLUDES})
  # Modules find their data tables (cooling, yields) here unless a parameter says otherwise.
  target_compile_definitions(mpsph_${name} PRIVATE MPSPH_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
  target_link_libraries(mpsph_${name} PUBLIC ${A_LIBS})
  foreach(d ${A_DEPS})
    if(TARGET mpsph_${d})
      target_link_libraries(mpsph_${name} PUBLIC mpsph_${d})
    endif()
  endforeach()
  set_property(GLOBAL APPEND PROPERTY MPSPH_AREA_LIBS mpsph_${name})
endfunction()

mpsph_area(core LIBS MPI::MPI_CXX OpenMP::OpenMP_CXX GSL::gsl Eigen3::Eigen)
target_compile_definitions(mpsph_core PRIVATE MPSPH_VERSION="${PROJECT_VERSION}")
target_include_directories(mpsph_core PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(mpsph_core mpsph_git_version)
mpsph_area(io DEPS core LIBS ${HDF5_C_LIBRARIES} INCLUDES ${HDF5_INCLUDE_DIRS})
mpsph_area(domain DEPS core)
mpsph_area(tree DEPS core domain)
mpsph_area(gravity DEPS core tree)
mpsph_area(sph DEPS core tree)
mpsph_area(cooling DEPS core sph)
mpsph_area(starform DEPS core sph)
mpsph_area(chemistry DEPS core sph)
mpsph_area(feedback DEPS core sph chemistry)
mpsph_area(time DEPS core gravity sph)
mpsph_area(sim DEPS core io domain tree gravity sph cooling starform chemistry feedback time
           LIBS PkgConfig::FFTW3)
get_property(MPSPH_AREA_LIBS GLOBAL PROPERTY MPSPH_AREA_LIBS)

add_executable(mpsph src/apps/mpsph_main.cpp)
target_link_libraries(mpsph PRIVATE ${MPSPH_AREA_LIBS})
target_compile_options(mpsph PRIVATE ${MPSPH_WARNINGS})

# IC models (ics/) as one library, shared by mpsph-ic and the tests.
file(GLOB ic_srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/ics/*.cpp)
add_library(mpsph_ics STATIC ${ic_srcs})
target_include_directories(mpsph_ics PUBLIC ${CMAKE_SOURCE_DIR}/ics)
target_link_libraries(mpsph_ics PUBLIC mpsph_io mpsph_core)
target_compile_options(mpsph_ics PRIVATE ${MPSPH_WARNINGS})
add_executable(mpsph-ic src/apps/ic_main.cpp)
target_link_libraries(mpsph-ic PRIVATE mpsph_ics)
target_compile_options(mpsph-ic PRIVATE ${MPSPH_WARNINGS})

if(MPSPH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
