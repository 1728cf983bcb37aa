# tests/host: the host library (src/host).
#   test_tvms     potential-energy mesh stiffness (gear_tvms.c)
#   test_derive   derived parameters (gear_derive.c, eqs. 5-10) and the
#                 parameter-file rules of gear_case.c
#   test_fmt      shortest round-trip decimals (gear_fmt.c): reference
#                 vectors (data/fmt_vectors.txt) and 10^7 random doubles
#                 (10^6 under the sanitizers, which slow strtod down)
# The parameter reader is also held end to end by tests/bad_inputs and
# tests/cli.
gear_check_test(test_derive SOURCES test_derive.c LIBS gear_host)
#   test_case_keys  the key table (gear_keys.c) and the reader it drives:
#                 every row reaches its field, hints, a case from key/value
#                 pairs, each diagnostic naming the key and line at fault
gear_check_test(test_case_keys SOURCES test_case_keys.c LIBS gear_host)
#   test_run_step  run preparation: the automatic step resolves the inputs'
#                 frequencies (sine, mesh frequency), a coarse dt warns, the
#                 work of a run is bounded up front
gear_check_test(test_run_step SOURCES test_run_step.c LIBS gear_host)
gear_check_test(test_fmt SOURCES test_fmt.c LIBS gear_host)
if(GEARC_SANITIZE)
  set_tests_properties(test_fmt PROPERTIES ENVIRONMENT
                       "CK_DEFAULT_TIMEOUT=300;GEAR_FMT_RANDOM=1000000")
endif()
# test_mat_missing: gear_mat.c built without libmatio (.mat refused naming
# libmatio-dev) and its row store; the MAT-files are tested in tools/tests.
# This copy of gear_mat.c does not see GEARC_HAVE_MATIO: that is a source
# property of the top directory's copy (source properties are per folder).
gear_check_test(test_mat_missing SOURCES test_mat_missing.c
  ${CMAKE_SOURCE_DIR}/src/host/gear_mat.c LIBS gear_host)
# test_tvms: the potential-energy mesh stiffness (gear_tvms.c) against hand
# figures, ross-rotordynamics' curves (tests/data/tvms) and ISO 6336-1
gear_check_test(test_tvms SOURCES test_tvms.c LIBS gear_host)
# test_init: a row of a gearc CSV as the initial state (gear_init.c:
# gear_init_read_row, init_from = FILE.csv ROW)
gear_check_test(test_init SOURCES test_init.c ${GEAR_TEST_SUPPORT}/test_suite.c
  LIBS gear_host)
# test_exact_blocks: --solver exact --summary with a sine torque, the terms
# block by block (gear_solve_exact_block.c) against the step-by-step closed
# form at every row (corners, long and one-step rows, sine loads, phases)
# (and the blocks' balance at every row, when src/analysis is built)
if(TARGET gear_analysis)
  gear_check_test(test_exact_blocks SOURCES test_exact_blocks.c LIBS gear_analysis)
else()
  gear_check_test(test_exact_blocks SOURCES test_exact_blocks.c LIBS gear_host)
endif()
