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
add_compile_definitions(_POSIX_C_SOURCE=200809L)

option(AUV_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
if(AUV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)
pkg_check_modules(MINIZIP REQUIRED IMPORTED_TARGET minizip)
find_package(ZLIB REQUIRED)

# SUNDIALS CVODE, linked statically so the FMU carries it (Debian's .a files are PIC).
find_library(SUNDIALS_CVODE_A NAMES libsundials_cvode.a REQUIRED)
find_library(SUNDIALS_NVECSERIAL_A NAMES libsundials_nvecserial.a REQUIRED)
find_library(SUNDIALS_SUNMATDENSE_A NAMES libsundials_sunmatrixdense.a REQUIRED)
find_library(SUNDIALS_SUNLINSOLDENSE_A NAMES libsundials_sunlinsoldense.a REQUIRED)
find_library(SUNDIALS_NLSNEWTON_A NAMES libsundials_sunnonlinsolnewton.a REQUIRED)
find_library(SUNDIALS_NLSFIXEDPOINT_A NAMES libsundials_sunnonlinsolfixedpoint.a REQUIRED)
find_library(SUNDIALS_GENERIC_A NAMES libsundials_generic.a)
add_library(sundials_static INTERFACE)
target_link_libraries(sundials_static INTERFACE
  ${SUNDIALS_CVODE_A} ${SUNDIALS_SUNLINSOLDENSE_A} ${SUNDIALS_SUNMATDENSE_A}
  ${SUNDIALS_NLSNEWTON_A} ${SUNDIALS_NLSFIXEDPOINT_A} ${SUNDIALS_NVECSERIAL_A})
if(SUNDIALS_GENERIC_A)
  target_link_libraries(sundials_static INTERFACE ${SUNDIALS_GENERIC_A})
endif()
target_link_libraries(sundials_static INTERFACE m)

enable_testing()

# Each area owns its own CMakeLists.txt.
foreach(dir src/model src/coeffs src/solver src/sim src/fmi src/vehicle_fmu src/autopilot
    src/autopilot_fmu src/fmurun fmu tests/unit tests/fmu tests/harness tests/scenarios tests/manoeuvres tests/reliability tests/bench tests/fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
