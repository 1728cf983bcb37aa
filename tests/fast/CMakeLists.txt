# tests/fast: the linear model's fast paths (gear_discrete.h: RK4 propagator,
# exact stepper, exporter). Pulled in by tests/CMakeLists.txt; uses its
# gear_check_test(). Reference matrices: data/ (data/gen_discrete.py).
set(GEAR_FAST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

gear_check_test(test_fast SOURCES test_fast.c ../test_util.c LIBS gear_host
  LABELS fast)
target_include_directories(test_fast PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(test_fast PRIVATE
  GEAR_FAST_DATA="${GEAR_FAST_DATA}" GEAR_C_COMPILER="${CMAKE_C_COMPILER}")

gear_check_test(test_fast_float SOURCES test_fast_float.c ../test_util.c
  LIBS gear_core_float LABELS fast)
target_include_directories(test_fast_float PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

# 60 s at 3000 rpm with the exact stepper, built against the double and the
# float core, compared with each other and with the stage-wise RK4 run.
foreach(kind double float)
  set(lib gear_core)
  if(kind STREQUAL "float")
    set(lib gear_core_float)
  endif()
  add_executable(longrun_exact_${kind} longrun_exact.c)
  target_compile_options(longrun_exact_${kind} PRIVATE ${GEAR_TEST_FLAGS})
  target_link_libraries(longrun_exact_${kind} PRIVATE ${lib} m)
endforeach()
gear_check_test(test_fast_longrun SOURCES test_fast_longrun.c ../longrun_rows.c LIBS gear_core
  LABELS fast)
target_compile_definitions(test_fast_longrun PRIVATE
  LONGRUN_EXACT_DOUBLE="$<TARGET_FILE:longrun_exact_double>"
  LONGRUN_EXACT_FLOAT="$<TARGET_FILE:longrun_exact_float>"
  LONGRUN_RK4_DOUBLE="$<TARGET_FILE:longrun_double>")
target_include_directories(test_fast_longrun PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(test_fast_longrun longrun_exact_double longrun_exact_float
  longrun_double)
