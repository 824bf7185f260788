find_package(GTest)
if(NOT GTest_FOUND)
  message(FATAL_ERROR "mpsph's tests need GoogleTest: install the Debian package 'libgtest-dev' (scripts/setup does this).")
endif()
include(GoogleTest)
find_package(Python3 COMPONENTS Interpreter REQUIRED)

# Everything a test may link: every area library that exists, plus the IC models.
set(MPSPH_ALL_LIBS ${MPSPH_AREA_LIBS})
list(APPEND MPSPH_ALL_LIBS mpsph_ics)

# Benchmarks and accuracy tools (run by scripts/bench, never by ctest).
foreach(b bench_gravity gravity_accuracy bench_sph)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/${b}.cpp)
    add_executable(${b} ${CMAKE_CURRENT_SOURCE_DIR}/bench/${b}.cpp)
    target_link_libraries(${b} PRIVATE ${MPSPH_ALL_LIBS})
    target_compile_options(${b} PRIVATE ${MPSPH_WARNINGS})
  endif()
endforeach()

# Environment every test sees: where the data tables and binaries are,
# permission for Open MPI to run as root inside containers, and one thread
# per process, since ctest runs tests side by side (the thread tests set
# their own counts).
set(MPSPH_TEST_ENV
  "MPSPH_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
  "MPSPH_BINARY_DIR=${CMAKE_BINARY_DIR}"
  "MPSPH_DATA_DIR=${CMAKE_SOURCE_DIR}/data"
  "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
  "OMPI_MCA_rmaps_base_oversubscribe=1" "OMP_NUM_THREADS=1")

# gtest_discover_tests splits a plain list: escape the separators.
string(REPLACE ";" "\\;" MPSPH_TEST_ENV_ESCAPED "${MPSPH_TEST_ENV}")

# One GoogleTest binary per folder: tests/unit/<area>/ -> unit_<area>
# (label quick); tests/physics/<scene>_quick.cpp and _slow.cpp -> one binary
# per label.
file(GLOB unit_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
foreach(dir ${unit_dirs})
  if(IS_DIRECTORY ${dir})
    get_filename_component(area ${dir} NAME)
    file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
    if(srcs)
      add_executable(unit_${area} ${srcs})
      target_link_libraries(unit_${area} PRIVATE ${MPSPH_ALL_LIBS} GTest::gtest GTest::gtest_main)
      target_compile_options(unit_${area} PRIVATE ${MPSPH_WARNINGS})
      gtest_discover_tests(unit_${area} TEST_PREFIX "unit.${area}." PROPERTIES LABELS quick
                           ENVIRONMENT "${MPSPH_TEST_ENV_ESCAPED}" DISCOVERY_TIMEOUT 60)
    endif()
  endif()
endforeach()

foreach(label quick slow)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/physics/*_${label}.cpp)
  if(srcs)
    add_executable(physics_${label} ${srcs})
    target_link_libraries(physics_${label} PRIVATE ${MPSPH_ALL_LIBS} GTest::gtest GTest::gtest_main)
    target_compile_options(physics_${label} PRIVATE ${MPSPH_WARNINGS})
    target_compile_definitions(physics_${label} PRIVATE MPSPH_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/data")
    gtest_discover_tests(physics_${label} TEST_PREFIX "physics." PROPERTIES LABELS ${label}
                         ENVIRONMENT "${MPSPH_TEST_ENV_ESCAPED}" DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# Command-line and MPI scenes driven by scripts: tests/cli/*.cmake style are
# plain add_test calls collected here.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cli.cmake)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz.cmake)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi.cmake)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/restart/restart.cmake)

# pytest, one ctest entry per file so failures are named.
file(GLOB pytests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
foreach(t ${pytests})
  get_filename_component(n ${t} NAME_WE)
  add_test(NAME python.${n}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(python.${n} PROPERTIES LABELS quick
    ENVIRONMENT "${MPSPH_TEST_ENV};PYTHONPATH=${CMAKE_SOURCE_DIR}/scripts")
endforeach()
