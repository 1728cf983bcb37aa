# gearc: a spur-gear pair (seed paper eqs. 1-4) as a static-memory C99 core,
# a host CLI, an optional SUNDIALS ARKode solver, a HIL loop and a firmware port.
cmake_minimum_required(VERSION 3.16)
project(gearc VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O2")

# --- what to build: one option per module ----------------------------------
# The core (src/core), the host library (src/host) and the CLI (src/cli) are
# always built; each optional module is one option here and one folder.
#   GEARC_WITH_HIL       src/hil: gearc --hil, CAN frames, SocketCAN and
#                        socketcand transports (POSIX)
#   GEARC_WITH_ANALYSIS  src/analysis: gearc --modes (LAPACK, loaded at run
#                        time) and the energy balance of --summary
#   GEARC_WITH_SUNDIALS  src/offline: the ARKode solvers; AUTO builds them when
#                        SUNDIALS >= 6 is found, ON requires it, OFF skips them
#   GEARC_WITH_MATIO     MAT-file output (-o run.mat) through libmatio, loaded
#                        at run time; AUTO when matio.h is found, ON requires
#                        it, OFF: .mat is refused naming the package
#   GEARC_WITH_FMU       src/fmu: build/fmu/gearc.fmu (FMI 3.0) and
#                        gearc-fmi2.fmu (FMI 2.0), `make fmu`; AUTO builds them
#                        when fmpy's FMI headers are in .venv, ON requires them
#   GEARC_TESTS          tests/: the Check tests; AUTO when Check is found
#   GEARC_WERROR, GEARC_SANITIZE, GEARC_FUZZ: warnings as errors, ASan+UBSan,
#                        the libFuzzer harnesses (clang)
option(GEARC_WITH_HIL "Build the HIL mode (src/hil: gearc --hil, CAN transports)" ON)
option(GEARC_WITH_ANALYSIS "Build src/analysis (gearc --modes, the energy balance)" ON)
set(GEARC_WITH_SUNDIALS AUTO CACHE STRING "Build the ARKode solvers (src/offline): AUTO, ON or OFF")
set_property(CACHE GEARC_WITH_SUNDIALS PROPERTY STRINGS AUTO ON OFF)
set(GEARC_WITH_MATIO AUTO CACHE STRING "MAT-file output through libmatio: AUTO, ON or OFF")
set_property(CACHE GEARC_WITH_MATIO PROPERTY STRINGS AUTO ON OFF)
set(GEARC_WITH_FMU AUTO CACHE STRING "Build the FMUs (src/fmu): AUTO, ON or OFF")
set_property(CACHE GEARC_WITH_FMU PROPERTY STRINGS AUTO ON OFF)
set(GEARC_TESTS AUTO CACHE STRING "Build the Check tests: AUTO, ON or OFF")
set_property(CACHE GEARC_TESTS PROPERTY STRINGS AUTO ON OFF)
# A cross build (a firmware toolchain file, e.g. firmware_port/cmake/
# arm-none-eabi.cmake) builds and installs the core alone: the same package
# (find_package(gearc): gearc::core, gearc::core_float; gearc.pc,
# gearc-float.pc) without the host-only parts.
if(CMAKE_CROSSCOMPILING)
  set(_gear_core_only_default ON)
else()
  set(_gear_core_only_default OFF)
endif()
option(GEARC_CORE_ONLY "Build and install the core only (default in a cross build)"
       ${_gear_core_only_default})
option(GEARC_WERROR "Treat warnings as errors" ON)
option(GEARC_SANITIZE "Build with AddressSanitizer + UBSan" OFF)
option(GEARC_FUZZ "Build the libFuzzer harnesses (clang)" OFF)

# Sanitizers for every object of the build (core, frame decoder, host, tests):
# directory-wide, before any target, so no flag list can miss them (issue 15).
if(GEARC_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# Flags for every target: bit-identical arithmetic on host and firmware.
set(GEARC_C_FLAGS -ffp-contract=off -fno-fast-math
    -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion)
if(GEARC_WERROR)
  list(APPEND GEARC_C_FLAGS -Werror)
endif()
# The core is held to more: no float ==, no shadowing, no casting away const.
set(GEARC_CORE_FLAGS ${GEARC_C_FLAGS} -Wshadow -Wfloat-equal -Wcast-qual -Wundef)
if(GEARC_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# --- the core: copyable C99, libm only -------------------------------------
include(cmake/gear_core_sources.cmake) # GEAR_CORE_SOURCES, shared with firmware_port

function(gear_core_library name)
  add_library(${name} STATIC ${GEAR_CORE_SOURCES})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${GEAR_GENERATED_INCLUDE}>
    $<INSTALL_INTERFACE:include>)
  target_compile_options(${name} PRIVATE ${GEARC_CORE_FLAGS})
  target_link_libraries(${name} PUBLIC m)
endfunction()

# The version header, from project(): GEAR_VERSION_MAJOR/MINOR/PATCH,
# GEAR_VERSION (numeric) and GEAR_VERSION_STRING in gear/gear_version.h.
math(EXPR GEAR_VERSION_NUMBER
  "${PROJECT_VERSION_MAJOR} * 10000 + ${PROJECT_VERSION_MINOR} * 100 + ${PROJECT_VERSION_PATCH}")
set(GEAR_GENERATED_INCLUDE ${CMAKE_CURRENT_BINARY_DIR}/generated/include)
configure_file(cmake/gear_version.h.in ${GEAR_GENERATED_INCLUDE}/gear/gear_version.h @ONLY)

gear_core_library(gear_core)
gear_core_library(gear_core_float)
target_compile_definitions(gear_core_float PUBLIC GEAR_USE_FLOAT)
add_library(gearc::core ALIAS gear_core)
add_library(gearc::core_float ALIAS gear_core_float)
set_target_properties(gear_core PROPERTIES EXPORT_NAME core)
set_target_properties(gear_core_float PROPERTIES EXPORT_NAME core_float)

if(NOT GEARC_CORE_ONLY)
# --- host library: parameter files, runs, solvers --------------------------
add_library(gear_host STATIC
  src/host/gear_case.c
  src/host/gear_case_derive.c
  src/host/gear_case_diag.c
  src/host/gear_case_lines.c
  src/host/gear_case_mesh.c
  src/host/gear_case_number.c
  src/host/gear_case_print.c
  src/host/gear_case_teeth.c
  src/host/gear_case_profile.c
  src/host/gear_csv.c
  src/host/gear_derive.c
  src/host/gear_fmt.c
  src/host/gear_keys.c
  src/host/gear_mat.c
  src/host/gear_output.c
  src/host/gear_run.c
  src/host/gear_run_budget.c
  src/host/gear_run_step.c
  src/host/gear_solve_energy.c
  src/host/gear_solve_energy_nl.c
  src/host/gear_solve_exact_energy.c
  src/host/gear_solve_exact_profile.c
  src/host/gear_solve_exact_pieces.c
  src/host/gear_solve_exact_block.c
  src/host/gear_solve_exact_vanloan.c
  src/host/gear_solve_fast.c
  src/host/gear_solver.c
  src/host/gear_tvms.c
  src/host/gear_init.c)
target_include_directories(gear_host PUBLIC src/host)
target_compile_options(gear_host PRIVATE ${GEARC_C_FLAGS})
target_link_libraries(gear_host PUBLIC gear_core)
# MAT-files: libmatio's header at build time, the library by dlopen when a
# .mat is written (it brings HDF5 and ~35 libraries: linking it would slow
# every gearc start several times).
if(NOT GEARC_WITH_MATIO STREQUAL "OFF")
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(MATIO QUIET matio)
  endif()
  find_path(GEARC_MATIO_INCLUDE matio.h HINTS ${MATIO_INCLUDE_DIRS})
  find_library(GEARC_MATIO_LIBRARY matio HINTS ${MATIO_LIBRARY_DIRS})
  if(GEARC_MATIO_INCLUDE AND GEARC_MATIO_LIBRARY)
    # the run-time name: libmatio.so.N (the SONAME of the development link)
    get_filename_component(_matio_real ${GEARC_MATIO_LIBRARY} REALPATH)
    get_filename_component(_matio_name ${_matio_real} NAME)
    string(REGEX REPLACE "^(libmatio\.so\.[0-9]+).*" "\\1" _matio_soname ${_matio_name})
    set_source_files_properties(src/host/gear_mat.c PROPERTIES COMPILE_DEFINITIONS
      "GEARC_HAVE_MATIO;GEARC_MATIO_SONAME=\"${_matio_soname}\"")
    target_include_directories(gear_host PRIVATE ${GEARC_MATIO_INCLUDE})
    target_link_libraries(gear_host PRIVATE ${CMAKE_DL_LIBS})
    message(STATUS "gearc: MAT-files through ${_matio_soname} (dlopen)")
  elseif(GEARC_WITH_MATIO STREQUAL "ON")
    message(FATAL_ERROR "libmatio not found: apt-get install libmatio-dev")
  else()
    message(STATUS "gearc: no libmatio (apt-get install libmatio-dev): .mat output refused")
  endif()
endif()

# --- optional modules: each folder defines its library ----------------------
if(GEARC_WITH_HIL)
  add_subdirectory(src/hil)      # gear_frames, gear_hil
endif()
if(GEARC_WITH_ANALYSIS)
  add_subdirectory(src/analysis) # gear_analysis
endif()
add_subdirectory(src/offline)    # gear_offline when SUNDIALS is there (GEARC_WITH_SUNDIALS)
add_subdirectory(src/fmu)        # the FMUs when the FMI headers are there (GEARC_WITH_FMU)

# --- the CLI: the one place where gearc is linked ---------------------------
include(cmake/gear_cli_sources.cmake) # GEAR_CLI_LIB_SOURCES, shared with tools/python
add_executable(gearc src/cli/gearc_main.c ${GEAR_CLI_LIB_SOURCES})
target_include_directories(gearc PRIVATE src/cli)
target_compile_options(gearc PRIVATE ${GEARC_C_FLAGS})
target_link_libraries(gearc PRIVATE gear_host)
set(GEARC_MODULES "")
if(GEARC_WITH_HIL)
  target_link_libraries(gearc PRIVATE gear_hil)            # defines GEARC_HAVE_HIL
  list(APPEND GEARC_MODULES hil)
endif()
if(GEARC_WITH_ANALYSIS)
  target_link_libraries(gearc PRIVATE gear_analysis)       # defines GEARC_HAVE_ANALYSIS
  list(APPEND GEARC_MODULES analysis)
endif()
if(TARGET gear_offline)
  target_link_libraries(gearc PRIVATE gear_offline)        # defines GEARC_HAVE_SUNDIALS
  list(APPEND GEARC_MODULES "offline(SUNDIALS ${SUNDIALS_VERSION})")
endif()
list(JOIN GEARC_MODULES ", " _gear_modules_text)
message(STATUS "gearc: core, host, cli + [${_gear_modules_text}]")

# --- tests and benchmarks ----------------------------------------------------
enable_testing()
if(NOT GEARC_TESTS STREQUAL "OFF")
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(CHECK QUIET IMPORTED_TARGET check)
  endif()
  if(CHECK_FOUND)
    add_subdirectory(tests)
  elseif(GEARC_TESTS STREQUAL "ON")
    message(FATAL_ERROR "Check not found: apt-get install check pkg-config")
  else()
    message(STATUS "Check not found: tests not built (make test installs it)")
  endif()
endif()
add_subdirectory(bench)
if(GEARC_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

endif() # NOT GEARC_CORE_ONLY

# --- install / export: find_package(gearc) and pkg-config -------------------
include(GNUInstallDirs)
install(TARGETS gear_core gear_core_float EXPORT gearcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/gear DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${GEAR_GENERATED_INCLUDE}/gear/gear_version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/gear)
if(NOT GEARC_CORE_ONLY)
  install(TARGETS gearc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(EXPORT gearcTargets NAMESPACE gearc::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gearc)
include(CMakePackageConfigHelpers)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/gearcConfig.cmake
     "include(\${CMAKE_CURRENT_LIST_DIR}/gearcTargets.cmake)\n")
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gearcConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gearcConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/gearcConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/gearc)
# Relocatable: the prefix is found from the .pc file's own place.
file(RELATIVE_PATH GEARC_PC_TO_PREFIX "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
configure_file(cmake/gearc.pc.in ${CMAKE_CURRENT_BINARY_DIR}/gearc.pc @ONLY)
configure_file(cmake/gearc-float.pc.in ${CMAKE_CURRENT_BINARY_DIR}/gearc-float.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gearc.pc ${CMAKE_CURRENT_BINARY_DIR}/gearc-float.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
