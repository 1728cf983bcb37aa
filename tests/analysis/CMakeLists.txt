# Model fidelity: derived parameters (host), the nonlinear mesh (core),
# modal analysis and energy balance (src/analysis).
gear_check_test(test_derive SOURCES test_derive.c LIBS gear_host)
