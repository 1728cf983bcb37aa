# check_no_sundials.cmake - gearc built without SUNDIALS: every ARKode solver
# (by --solver and by `solver =` through --set) exits 2 with a message naming
# libsundials-dev, prints no CSV and leaves no -o file; rk4 still runs.
#
#   cmake -DGEARC=path/to/gearc -DPARAMS=case.params -P check_no_sundials.cmake
#   cmake -DSOURCE_DIR=src -DBUILD_DIR=dir [-DC_COMPILER=cc] -DPARAMS=...
#         -P check_no_sundials.cmake     (configures and builds that gearc
#                                          with -DGEARC_WITH_SUNDIALS=OFF)
if(DEFINED SOURCE_DIR)
  set(_cc "")
  if(C_COMPILER)
    set(_cc -DCMAKE_C_COMPILER=${C_COMPILER})
  endif()
  execute_process(
    COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${BUILD_DIR}
            -DCMAKE_BUILD_TYPE=Release -DGEARC_WITH_SUNDIALS=OFF -DGEARC_TESTS=OFF
            ${_cc}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "configure with GEARC_WITH_SUNDIALS=OFF failed:\n${out}\n${err}")
  endif()
  if(NOT out MATCHES "ARKode solvers: off")
    message(FATAL_ERROR "GEARC_WITH_SUNDIALS=OFF not reported:\n${out}")
  endif()
  execute_process(
    COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target gearc -j 2
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "gearc without SUNDIALS failed to build:\n${out}\n${err}")
  endif()
  set(GEARC ${BUILD_DIR}/gearc)
endif()

get_filename_component(_out "${CMAKE_CURRENT_BINARY_DIR}/no_sundials_out.csv" ABSOLUTE)
file(REMOVE ${_out})
foreach(arg "--solver;arkode" "--solver;arkode-implicit" "--solver;arkode-rk4"
            "--set;solver=arkode")
  execute_process(COMMAND ${GEARC} --batch ${PARAMS} ${arg} -o ${_out}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 2)
    message(FATAL_ERROR "gearc ${arg}: exit ${rc}, expected 2; stderr: ${err}")
  endif()
  if(NOT err MATCHES "built without SUNDIALS: install libsundials-dev")
    message(FATAL_ERROR "gearc ${arg}: message does not name libsundials-dev: ${err}")
  endif()
  if(EXISTS ${_out} OR NOT out STREQUAL "")
    message(FATAL_ERROR "gearc ${arg}: wrote output although it failed")
  endif()
  message(STATUS "gearc ${arg}: exit 2: ${err}")
endforeach()
execute_process(COMMAND ${GEARC} --batch ${PARAMS} --t-end 0.001
  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gearc without SUNDIALS: rk4 failed (exit ${rc}): ${err}")
endif()
