# firmware_port/CMakeLists.txt - gearc's core linked into Cortex-M firmware
# images for QEMU's MPS2 boards. A standalone project: configure it on its
# own with the toolchain file; it compiles the core's sources itself (the
# list in ../cmake/gear_core_sources.cmake).
#
#   cmake -S firmware_port -B firmware_port/build \
#         -DCMAKE_TOOLCHAIN_FILE=firmware_port/cmake/arm-none-eabi.cmake
#   cmake --build firmware_port/build
#
# Variants (core library gear_core_<v>, image gear_fw_<v>.elf):
#   m4f_float   Cortex-M4F, hard float, GEAR_USE_FLOAT   -> mps2-an386
#   m4f_double  Cortex-M4F, hard float ABI, double core  -> mps2-an386
#   m3_double   Cortex-M3, soft float, double core       -> mps2-an385
#   m3_float    Cortex-M3, soft float, GEAR_USE_FLOAT    -> mps2-an385
#   m0p_float   Cortex-M0+ (ARMv6-M), soft float, GEAR_USE_FLOAT -> microbit
#               (QEMU's Cortex-M0: the same ARMv6-M instruction set)
cmake_minimum_required(VERSION 3.16)
project(gearc_firmware C)

if(NOT CMAKE_C_COMPILER_ID STREQUAL "GNU" OR NOT CMAKE_SYSTEM_NAME STREQUAL "Generic")
    message(FATAL_ERROR "configure with -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake")
endif()

set(GEAR_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. CACHE PATH "gearc source tree")
set(GEAR_FW_OPT "-O2" CACHE STRING "optimisation flag of the images and the core")

# The core's source list, shared with the host build.
include(${GEAR_ROOT}/cmake/gear_core_sources.cmake)
list(TRANSFORM GEAR_CORE_SOURCES PREPEND ${GEAR_ROOT}/)

set(GEAR_FW_APP_SOURCES
    app/gear_app.c app/gear_app_main.c app/gear_cmd_script.c app/gear_fmt.c
    app/gear_selftest.c)
set(GEAR_FW_MPS2_SOURCES
    boards/mps2/startup.c boards/mps2/main.c boards/mps2/semihost.c
    boards/mps2/systick.c boards/mps2/fault.c boards/mps2/bench.c
    boards/mps2/errno.c boards/mps2/icount.c)
set(GEAR_FW_MPS2_LD ${CMAKE_CURRENT_SOURCE_DIR}/boards/mps2/mps2.ld)
set(GEAR_FW_MICROBIT_LD ${CMAKE_CURRENT_SOURCE_DIR}/boards/mps2/microbit.ld)
# The linker script of a variant: the M0+ images run on QEMU's microbit.
function(gear_fw_ld out variant)
    if(variant MATCHES "^m0p")
        set(${out} ${GEAR_FW_MICROBIT_LD} PARENT_SCOPE)
    else()
        set(${out} ${GEAR_FW_MPS2_LD} PARENT_SCOPE)
    endif()
endfunction()

# gear_fw_variant(<name> <cpu flags list var> <float: ON|OFF>)
function(gear_fw_variant name cpu_flags_var use_float)
    set(cpu ${${cpu_flags_var}})
    set(defs "")
    if(use_float)
        set(defs GEAR_USE_FLOAT)
    endif()

    # The copyable core: exactly the host's sources, no platform defines.
    add_library(gear_core_${name} STATIC ${GEAR_CORE_SOURCES})
    target_include_directories(gear_core_${name} PUBLIC ${GEAR_ROOT}/include)
    target_compile_definitions(gear_core_${name} PUBLIC ${defs})
    target_compile_options(gear_core_${name} PUBLIC ${cpu} ${GEAR_FW_OPT})

    gear_fw_ld(ld ${name})
    add_executable(gear_fw_${name} ${GEAR_FW_APP_SOURCES} ${GEAR_FW_MPS2_SOURCES})
    set_target_properties(gear_fw_${name} PROPERTIES SUFFIX ".elf")
    target_include_directories(gear_fw_${name} PRIVATE include app boards/mps2)
    target_link_libraries(gear_fw_${name} PRIVATE gear_core_${name} m)
    target_link_options(gear_fw_${name} PRIVATE ${cpu}
        -T${ld} -Wl,-Map=$<TARGET_FILE_DIR:gear_fw_${name}>/gear_fw_${name}.map)
    set_target_properties(gear_fw_${name} PROPERTIES LINK_DEPENDS ${ld})
endfunction()

gear_fw_variant(m4f_float GEAR_ARM_M4F_FLAGS ON)
gear_fw_variant(m4f_double GEAR_ARM_M4F_FLAGS OFF)
gear_fw_variant(m3_double GEAR_ARM_M3_FLAGS OFF)
gear_fw_variant(m3_float GEAR_ARM_M3_FLAGS ON)
gear_fw_variant(m0p_float GEAR_ARM_M0P_FLAGS ON)

# The minimal applications of the README's firmware example (min/): what an
# exact-only and a linear-RK4 application link (nm check, flash and RAM in
# make firmware). Board: startup, semihosting, SysTick, fault, icount only.
set(GEAR_FW_MIN_BOARD
    boards/mps2/startup.c boards/mps2/semihost.c boards/mps2/systick.c
    boards/mps2/fault.c boards/mps2/errno.c boards/mps2/icount.c app/gear_fmt.c)
# gear_fw_min(<app: exact|rk4|rk4_table|params> <variant>)
function(gear_fw_min app variant cpu_flags_var)
    set(t gear_fw_min_${app}_${variant})
    gear_fw_ld(ld ${variant})
    add_executable(${t} min/min_${app}.c ${GEAR_FW_MIN_BOARD})
    set_target_properties(${t} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${ld})
    target_include_directories(${t} PRIVATE include app boards/mps2)
    target_link_libraries(${t} PRIVATE gear_core_${variant} m)
    target_link_options(${t} PRIVATE ${${cpu_flags_var}}
        -T${ld} -Wl,-Map=$<TARGET_FILE_DIR:${t}>/${t}.map)
endfunction()
gear_fw_min(exact m4f_float GEAR_ARM_M4F_FLAGS)
gear_fw_min(rk4 m4f_float GEAR_ARM_M4F_FLAGS)
gear_fw_min(rk4_table m4f_float GEAR_ARM_M4F_FLAGS)
gear_fw_min(exact m3_float GEAR_ARM_M3_FLAGS)
gear_fw_min(exact m0p_float GEAR_ARM_M0P_FLAGS)
# the RK4 apps on the other targets: the README table's RK4 rows per target
gear_fw_min(rk4 m3_float GEAR_ARM_M3_FLAGS)
gear_fw_min(rk4_table m3_float GEAR_ARM_M3_FLAGS)
gear_fw_min(rk4 m0p_float GEAR_ARM_M0P_FLAGS)
gear_fw_min(rk4_table m0p_float GEAR_ARM_M0P_FLAGS)
gear_fw_min(params m4f_float GEAR_ARM_M4F_FLAGS)
gear_fw_min(params m0p_float GEAR_ARM_M0P_FLAGS)

# Freestanding check of the core (M4F, float and double): the core must
# compile with -ffreestanding; only <math.h> comes from the C library.
foreach(real float double)
    add_library(gear_core_freestanding_${real} OBJECT ${GEAR_CORE_SOURCES})
    target_include_directories(gear_core_freestanding_${real} PRIVATE ${GEAR_ROOT}/include)
    target_compile_options(gear_core_freestanding_${real} PRIVATE
        ${GEAR_ARM_M4F_FLAGS} ${GEAR_FW_OPT} -ffreestanding)
    if(real STREQUAL "float")
        target_compile_definitions(gear_core_freestanding_${real} PRIVATE GEAR_USE_FLOAT)
    endif()
endforeach()

# The mesh-table case (potential-energy stiffness from an exported table,
# issue 14): its images, when test_mesh_table.sh has exported the header.
include(${CMAKE_CURRENT_SOURCE_DIR}/mesh/mesh.cmake)
