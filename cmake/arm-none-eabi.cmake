# SPDX-License-Identifier: Apache-2.0
# arm-none-eabi.cmake — CMake toolchain file for the Cortex-M4 build (no FPU, soft float ABI).
#
#   cmake -S . -B build/m4 -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake
#
# Compiler: Debian's gcc-arm-none-eabi (12.2) with newlib. Code generation:
#   -mcpu=cortex-m4 -mthumb -mfloat-abi=soft   ARMv7E-M, Thumb-2, every float op would become
#                                              an __aeabi_f*/__aeabi_d* call (gate_no_float)
#   -ffunction-sections -fdata-sections        one section per function/object, so the link
#                                              drops what nothing references (--gc-sections)
#   -fstack-usage -fcallgraph-info=su          <obj>.su (frame per function) and <obj>.ci
#                                              (call graph with frames) beside every object,
#                                              read by tools/size-report
# Optimisation: -O2 (RelWithDebInfo, the project's default build type). -O2 because the
# figure of merit of this firmware is instructions per 1 kHz tick (docs/design.md §9) and flash
# is plentiful (tools/size-report shows the margin). -DCMAKE_BUILD_TYPE=MinSizeRel gives
# -Os; the results must not change with it (integer code, no optimisation-dependent
# behaviour; the ctl_bitexact_* tests compare against the host build).
#
# Link flags here are only the architecture and --gc-sections: the flashable image
# (hal/target: own start-up, -nostartfiles) and the qemu test images
# (cmake/CabsuspQemu.cmake: newlib + rdimon semihosting) add their own.

set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CABSUSP_ARM_PREFIX arm-none-eabi- CACHE STRING "Prefix of the Arm GNU toolchain programs")

find_program(CMAKE_C_COMPILER   NAMES ${CABSUSP_ARM_PREFIX}gcc REQUIRED)
find_program(CMAKE_ASM_COMPILER NAMES ${CABSUSP_ARM_PREFIX}gcc REQUIRED)
find_program(CMAKE_AR           NAMES ${CABSUSP_ARM_PREFIX}ar REQUIRED)
find_program(CMAKE_RANLIB       NAMES ${CABSUSP_ARM_PREFIX}ranlib REQUIRED)
find_program(CMAKE_OBJCOPY      NAMES ${CABSUSP_ARM_PREFIX}objcopy REQUIRED)
find_program(CMAKE_SIZE         NAMES ${CABSUSP_ARM_PREFIX}size REQUIRED)
find_program(CMAKE_NM           NAMES ${CABSUSP_ARM_PREFIX}nm REQUIRED)

# The compiler cannot link a program without a linker script and start-up code:
# let CMake's compiler checks build a static library instead.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(CABSUSP_M4_ARCH_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=soft")
set(CMAKE_C_FLAGS_INIT
    "${CABSUSP_M4_ARCH_FLAGS} -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su")
set(CMAKE_ASM_FLAGS_INIT "${CABSUSP_M4_ARCH_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${CABSUSP_M4_ARCH_FLAGS} -Wl,--gc-sections")

# Optimisation comes from the build type, CMake's GNU defaults: RelWithDebInfo (the
# project's default) -O2 -g, MinSizeRel -Os, Release -O3, Debug -O0 -g.

# Executables get the .elf suffix from their own SUFFIX property (hal/target and
# cabsusp_add_qemu_executable set it), so the host build's names stay plain.

# Never pick up host programs' libraries or headers.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
