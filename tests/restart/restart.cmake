# Checkpoint/resume tests (issue 18): the mpsph binary on 1 rank and under
# `mpirun -np 2`, driven by tests/restart/restart_test.sh.
set(restart_cases adiabatic:1 adiabatic:2 multiphase:1 multiphase:2 feedback:1 feedback:2
    timer_and_stop_file:1 faults:1)
if(MPSPH_MPIRUN AND MPSPH_MPI_TESTS)
  list(APPEND restart_cases rank_count:2)
endif()
foreach(c ${restart_cases})
  string(REPLACE ":" ";" parts ${c})
  list(GET parts 0 name)
  list(GET parts 1 np)
  if(np GREATER 1 AND NOT (MPSPH_MPIRUN AND MPSPH_MPI_TESTS))
    continue()
  endif()
  add_test(NAME restart.${name}_${np}rank
           COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/restart_test.sh ${name} ${np} $<TARGET_FILE:mpsph>
                   $<TARGET_FILE:mpsph-ic> $<TARGET_FILE:mpi_tool> ${CMAKE_CURRENT_BINARY_DIR}/restart/${name}_${np})
  set_tests_properties(restart.${name}_${np}rank PROPERTIES LABELS quick TIMEOUT 300
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMP_NUM_THREADS=1")
endforeach()
