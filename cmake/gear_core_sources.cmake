# The copyable core's sources: the one list, read by the host build
# (CMakeLists.txt) and by the firmware images (firmware_port/CMakeLists.txt).
# Paths are relative to the gearc source tree. A new file in src/core/ is
# added here, nowhere else.
set(GEAR_CORE_SOURCES
  src/core/gear_discrete.c
  src/core/gear_error.c
  src/core/gear_expm.c
  src/core/gear_linear.c
  src/core/gear_mesh.c
  src/core/gear_mesh_setup.c
  src/core/gear_modal.c
  src/core/gear_model.c
  src/core/gear_params.c
  src/core/gear_profile.c
  src/core/gear_rk4.c
  src/core/gear_rk4_events.c
  src/core/gear_rk4_linear.c
  src/core/gear_state.c
  src/core/gear_tick.c
  src/core/gear_tick_exact.c
  src/core/gear_tick_full.c
  src/core/gear_tick_rk4.c
  src/core/gear_tick_table.c)
