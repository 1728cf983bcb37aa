# src/analysis: gearc --modes (natural frequencies, damping ratios, mode
# shapes; LAPACK dgeev) and the energy balance of --summary. Host only.
# Without LAPACK (apt-get install liblapack-dev) the module still builds
# and --modes exits 2 naming the package.
find_package(LAPACK QUIET)

add_library(gear_analysis STATIC gear_modes.c gear_energy.c)
target_include_directories(gear_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(gear_analysis PRIVATE ${GEARC_C_FLAGS})
target_compile_definitions(gear_analysis INTERFACE GEARC_HAVE_ANALYSIS)
target_link_libraries(gear_analysis PUBLIC gear_host m)
if(LAPACK_FOUND)
  target_compile_definitions(gear_analysis PRIVATE GEARC_HAVE_LAPACK)
  target_link_libraries(gear_analysis PRIVATE ${LAPACK_LIBRARIES})
  message(STATUS "gearc --modes: LAPACK (${LAPACK_LIBRARIES})")
else()
  message(STATUS "gearc --modes: not built (LAPACK not found; apt-get install liblapack-dev)")
endif()

set(GEARC_HAVE_LAPACK ${LAPACK_FOUND} PARENT_SCOPE) # for tests/analysis
set(GEARC_CLI_MODULES ${GEARC_CLI_MODULES} gear_analysis PARENT_SCOPE)
