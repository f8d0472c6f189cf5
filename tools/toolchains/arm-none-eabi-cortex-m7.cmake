# Cortex-M7 with double-precision FPU, bare metal (newlib).
# Debian: gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib libnewlib-arm-none-eabi.
#   cmake -B build-m7 -DCMAKE_TOOLCHAIN_FILE=tools/toolchains/arm-none-eabi-cortex-m7.cmake
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)  # no startup code to link a test program

# -ffp-contract=off: no fused multiply-add, so doubles round as on the host
# (x86-64 has no FMA by default) and the M7 plans bit-identical paths and
# costs (firmware_m7_matches_host).
set(_cpu "-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard -ffunction-sections -fdata-sections -ffp-contract=off")
set(CMAKE_C_FLAGS_INIT "${_cpu}")
set(CMAKE_CXX_FLAGS_INIT "${_cpu} -fno-exceptions -fno-rtti")
set(CMAKE_EXE_LINKER_FLAGS_INIT "--specs=nano.specs --specs=nosys.specs -Wl,--gc-sections")

set(AUVPLAN_BARE_METAL ON CACHE BOOL "Build only core/node and the bare-metal example")
