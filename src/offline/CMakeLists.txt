# src/offline: the SUNDIALS ARKode solvers (arkode, arkode-implicit,
# arkode-rk4), host only. Always read by the top-level CMakeLists.txt, which
# links gear_offline into gearc when this file defines it.
# GEARC_WITH_SUNDIALS (top level): AUTO builds the solvers when SUNDIALS >= 6
# is found, ON requires it, OFF skips it. Without them gearc still builds, and
# asking for an ARKode solver exits 2 naming the package to install
# (libsundials-dev).
#
# SUNDIALS 6.x (Debian/Ubuntu libsundials-dev 6.4.1) names its base library
# `generic`, 7.x `core`; both provide SUNDIALS::arkode, ::nvecserial,
# ::sunlinsoldense and ::sunmatrixdense. API differences: gear_sundials_compat.h.
# Both are tested: 6.4.1 in the main build, 7.9 in make test-sundials7
# (-DSUNDIALS_DIR=<the sundials4py wheel>/lib64/cmake/sundials).
set(_gear_sundials_modes AUTO ON OFF)
if(NOT GEARC_WITH_SUNDIALS IN_LIST _gear_sundials_modes)
  message(FATAL_ERROR
    "GEARC_WITH_SUNDIALS must be AUTO, ON or OFF (got '${GEARC_WITH_SUNDIALS}')")
endif()
if(GEARC_WITH_SUNDIALS STREQUAL "OFF")
  message(STATUS "ARKode solvers: off (GEARC_WITH_SUNDIALS=OFF)")
  return()
endif()

function(gear_sundials_missing why)
  if(GEARC_WITH_SUNDIALS STREQUAL "ON")
    message(FATAL_ERROR "ARKode solvers: ${why}. Install libsundials-dev "
      "(apt-get install libsundials-dev) or configure with -DGEARC_WITH_SUNDIALS=AUTO/OFF")
  endif()
  message(STATUS "ARKode solvers: not built (${why}; apt-get install libsundials-dev)")
endfunction()

if(GEARC_WITH_SUNDIALS STREQUAL "ON")
  find_package(SUNDIALS CONFIG)
else()
  find_package(SUNDIALS CONFIG QUIET)
endif()
if(NOT SUNDIALS_FOUND)
  gear_sundials_missing("SUNDIALS not found")
  return()
endif()
if(SUNDIALS_VERSION VERSION_LESS 6.0)
  gear_sundials_missing("SUNDIALS ${SUNDIALS_VERSION} is older than 6.0")
  return()
endif()

if(TARGET SUNDIALS::core)
  set(_gear_sundials_base SUNDIALS::core)      # 7.x
elseif(TARGET SUNDIALS::generic)
  set(_gear_sundials_base SUNDIALS::generic)   # 6.x
else()
  gear_sundials_missing("SUNDIALS ${SUNDIALS_VERSION} has neither SUNDIALS::core nor SUNDIALS::generic")
  return()
endif()
foreach(_t arkode nvecserial sunlinsoldense sunmatrixdense)
  if(NOT TARGET SUNDIALS::${_t})
    gear_sundials_missing("SUNDIALS ${SUNDIALS_VERSION} lacks the target SUNDIALS::${_t}")
    return()
  endif()
endforeach()

add_library(gear_offline STATIC gear_arkode.c gear_arkode_setup.c
  gear_arkode_energy.c gear_arkode_events.c)
target_include_directories(gear_offline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(gear_offline PRIVATE ${GEARC_C_FLAGS})
target_compile_definitions(gear_offline PUBLIC GEARC_HAVE_SUNDIALS)
target_link_libraries(gear_offline
  PUBLIC gear_host
  PRIVATE SUNDIALS::arkode SUNDIALS::nvecserial SUNDIALS::sunlinsoldense
          SUNDIALS::sunmatrixdense ${_gear_sundials_base})
message(STATUS "ARKode solvers: SUNDIALS ${SUNDIALS_VERSION} (${_gear_sundials_base})")

set(SUNDIALS_VERSION ${SUNDIALS_VERSION} PARENT_SCOPE) # for the top-level summary
