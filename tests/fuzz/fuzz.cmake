# The broken-input suite (issue 21): tests/fuzz/bad_inputs.py generates each
# case's inputs (nothing binary is committed) and checks the exit status, the
# message and that no output folder was damaged. One quick test per case.
set(MPSPH_FUZZ_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/bad_inputs.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MPSPH_FUZZ_SCRIPT})
execute_process(COMMAND ${Python3_EXECUTABLE} ${MPSPH_FUZZ_SCRIPT} list
                OUTPUT_VARIABLE fuzz_cases RESULT_VARIABLE fuzz_rc OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT fuzz_rc EQUAL 0)
  message(FATAL_ERROR "tests/fuzz/bad_inputs.py list failed (needs numpy): ${fuzz_rc}")
endif()
string(REPLACE "\n" ";" fuzz_cases "${fuzz_cases}")
foreach(c ${fuzz_cases})
  add_test(NAME fuzz.${c}
           COMMAND ${Python3_EXECUTABLE} ${MPSPH_FUZZ_SCRIPT} run ${c} $<TARGET_FILE_DIR:mpsph>
                   ${CMAKE_CURRENT_BINARY_DIR}/fuzz)
  set_tests_properties(fuzz.${c} PROPERTIES LABELS quick TIMEOUT 120 SKIP_RETURN_CODE 77
                       ENVIRONMENT "${MPSPH_TEST_ENV}")
endforeach()
