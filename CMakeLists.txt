cmake_minimum_required(VERSION 3.25)
project(auv_fmu VERSION 0.1.0 LANGUAGES C)

# C11, warnings on and clean; every library is PIC because it ends up inside an FMU.
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)
# GCC expands a copy of a few hundred bytes of known size into `rep movsq`, which costs some
# 20 ns on recent AMD cores where libc's memcpy takes a few; an FMU state copies such blocks
# before every step of a rollback host (docs/performance.md), so block moves call memcpy.
if(CMAKE_C_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  add_compile_options(-mstringop-strategy=libcall)
endif()
add_compile_definitions(_POSIX_C_SOURCE=200809L)

option(AUV_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
if(AUV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(AUV_WIN64_SUBBUILD)
  # The win64 sub-build (fmu/deps/Win64.cmake starts it with the mingw-w64 toolchain): the
  # libraries of the FMUs from the same sources, then the DLLs and Windows programs, fmurun.exe
  # among them.
  include(fmu/deps/Dependencies.cmake)
  include(fmu/deps/Win64.cmake)
  foreach(dir src/port src/model src/coeffs src/solver src/sim src/fmi src/vehicle_fmu
          src/autopilot src/autopilot_fmu src/fmurun fmu/win64)
    add_subdirectory(${dir})
  endforeach()
  return()
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(MINIZIP REQUIRED IMPORTED_TARGET minizip)
find_package(ZLIB REQUIRED)
# What fmurun reads zip archives with (the win64 sub-build's is in Dependencies.cmake).
add_library(auv_unzip INTERFACE)
target_link_libraries(auv_unzip INTERFACE PkgConfig::MINIZIP ZLIB::ZLIB)

# glibc symbol pinning for binaries that must load on every glibc since 2.28 (see
# fmu/deps/glibc_2_28.h); it applies to our code and to the dependency builds alike.
include(fmu/deps/Portability.cmake)
# win64 DLLs for every FMU and fmurun.exe, cross-built with mingw-w64 in a sub-build
# (AUV_WIN64); first, because it decides which source packages Dependencies.cmake fetches.
include(fmu/deps/Win64.cmake)
# SUNDIALS (target sundials_static) and libxml2 (target auv_libxml2) for everything that
# goes into an FMU, built from Debian's source packages. The host and the tests link the
# same libraries, so no binary mixes two copies of libxml2.
include(fmu/deps/Dependencies.cmake)

enable_testing()

# The platforms the FMUs carry binaries for: "<FMI 2.0 binaries directory>=<FMI 3.0 platform
# tuple>". Each FMI 3.0 .fmu gets every binaries/<2.0 directory>/ its 2.0 tree has, under
# the tuple's name (fmu/fmi3_tree.cmake); a new platform of the 2.0 FMUs is one entry here.
set(AUV_FMI3_PLATFORMS "linux64=x86_64-linux,win64=x86_64-windows")

# Each area owns its own CMakeLists.txt.
foreach(dir src/port src/model src/coeffs src/solver src/sim src/fmi src/vehicle_fmu src/autopilot
    src/autopilot_fmu src/fmurun fmu tests/unit tests/fmu tests/harness tests/scenarios tests/manoeuvres tests/reliability tests/portable tests/bench tests/fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
auv_win64_subbuild()
