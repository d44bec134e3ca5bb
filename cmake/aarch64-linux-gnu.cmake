# Cross-compiling for 64-bit Arm with Debian's cross compiler (g++-aarch64-linux-gnu) against a
# sysroot of Debian arm64 packages, given as -DCMAKE_SYSROOT=DIR (scripts/test-arm64.sh makes one).
# Test programs run under qemu-user: QEMU_CPU in the environment picks the emulated CPU.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
if(NOT CMAKE_SYSROOT)
  message(FATAL_ERROR "aarch64 toolchain: pass -DCMAKE_SYSROOT=<arm64 sysroot>")
endif()
# Libraries, headers and packages from the sysroot only; programs (cmake, ninja) from the host.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L ${CMAKE_SYSROOT})
