# Model fidelity: derived parameters (host), the nonlinear mesh (core),
# modal analysis and energy balance (src/analysis).
gear_check_test(test_derive SOURCES test_derive.c LIBS gear_host)
# the nonlinear mesh; against ARKode when it is built
set(_mesh_libs gear_host)
if(TARGET gear_offline)
  list(APPEND _mesh_libs gear_offline)
endif()
gear_check_test(test_mesh SOURCES test_mesh.c LIBS ${_mesh_libs})
gear_check_test(test_mesh_float SOURCES test_mesh_float.c LIBS gear_core_float)
if(TARGET gear_analysis AND GEARC_HAVE_LAPACK)
  gear_check_test(test_modes_energy SOURCES test_modes_energy.c LIBS gear_analysis)
endif()
