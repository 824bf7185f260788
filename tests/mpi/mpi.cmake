# Multi-rank acceptance tests (issue 6): the mpsph binary under
# `mpirun --oversubscribe -np 1/2/4`, driven by tests/mpi/mpi_test.sh.
find_program(MPSPH_MPIRUN NAMES mpirun mpiexec)
option(MPSPH_MPI_TESTS "Run the multi-rank tests (they need mpirun)" ON)
if(MPSPH_MPI_TESTS AND NOT MPSPH_MPIRUN)
  # Fail loudly rather than let the multi-rank tests vanish from the suite.
  message(WARNING "mpsph: mpirun not found, so the multi-rank tests cannot run: install openmpi-bin "
                  "(scripts/setup does), or configure with -DMPSPH_MPI_TESTS=OFF to leave them out on purpose")
  add_test(NAME mpi.mpirun_available
           COMMAND ${CMAKE_COMMAND} -E echo "mpirun not found: the multi-rank tests did not run")
  set_tests_properties(mpi.mpirun_available PROPERTIES LABELS quick WILL_FAIL TRUE)
endif()
if(MPSPH_MPIRUN)
  message(STATUS "mpsph: multi-rank tests with ${MPSPH_MPIRUN}")
elseif(NOT MPSPH_MPI_TESTS)
  message(STATUS "mpsph: multi-rank tests switched off (MPSPH_MPI_TESTS=OFF)")
endif()
add_executable(mpi_tool ${CMAKE_CURRENT_LIST_DIR}/mpi_tool.cpp)
target_link_libraries(mpi_tool PRIVATE mpsph_ics mpsph_io mpsph_domain mpsph_core)
target_compile_options(mpi_tool PRIVATE ${MPSPH_WARNINGS})
if(MPSPH_MPIRUN AND MPSPH_MPI_TESTS)
  foreach(c sedov_ranks_agree plummer_ranks_agree collapse_ranks_agree multiphase_cooling_ranks_agree
            starform_enrichment_ranks_agree feedback_ranks_agree threads_agree same_ranks_bit_identical
            snapshot_across_rank_counts multi_file_snapshots all_gas_in_one_octant empty_rank border_crossing parallel_ic_read error_on_rank_2)
    add_test(NAME mpi.${c}
             COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/mpi_test.sh ${c} $<TARGET_FILE:mpsph> $<TARGET_FILE:mpsph-ic>
                     $<TARGET_FILE:mpi_tool> ${CMAKE_CURRENT_BINARY_DIR}/mpi/${c})
    set_tests_properties(mpi.${c} PROPERTIES LABELS quick TIMEOUT 120
                         ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMP_NUM_THREADS=1")
  endforeach()
endif()

# Decomposition, exchange and replica on 4 ranks (GoogleTest, one process per rank).
add_executable(domain_mpi_test ${CMAKE_CURRENT_LIST_DIR}/domain_mpi_test.cpp)
target_link_libraries(domain_mpi_test PRIVATE mpsph_domain mpsph_core GTest::gtest)
target_compile_options(domain_mpi_test PRIVATE ${MPSPH_WARNINGS})
if(MPSPH_MPIRUN AND MPSPH_MPI_TESTS)
  add_test(NAME mpi.domain_unit_4_ranks COMMAND ${MPSPH_MPIRUN} --oversubscribe -np 4 $<TARGET_FILE:domain_mpi_test>)
  set_tests_properties(mpi.domain_unit_4_ranks PROPERTIES LABELS quick TIMEOUT 60
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")
endif()
