# The win64 sub-build (see fmu/deps/Win64.cmake): each FMU's DLL from the same objects as its
# linux64 shared object, with the identity file (GUID) the native build generated, written
# into the native build's FMU tree; and the Windows test programs.
#   AUV_WIN64_NATIVE_DIR  the native build folder (identity files)
#   AUV_WIN64_FMU_ROOT    its fmu/ folder (FMU trees)
#   AUV_WIN64_FMUS        the modelIdentifiers to build
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Static libgcc and winpthreads: the DLL imports Windows system DLLs only.
set(AUV_WIN64_LINK_OPTIONS -static -static-libgcc -Wl,--exclude-libs,ALL)

# auv_win64_fmu(ID IDENTITY_C OBJECTS_TARGET LIBS...)
function(auv_win64_fmu id identity objs)
  add_library(${id} SHARED $<TARGET_OBJECTS:${objs}> ${identity})
  target_include_directories(${id} PRIVATE ${CMAKE_SOURCE_DIR}/src/fmi
                             ${CMAKE_SOURCE_DIR}/src/vehicle_fmu ${CMAKE_SOURCE_DIR}/src/autopilot
                             ${CMAKE_SOURCE_DIR}/src/autopilot_fmu)
  target_link_libraries(${id} PRIVATE ${ARGN})
  set_target_properties(${id} PROPERTIES PREFIX "" OUTPUT_NAME ${id} C_VISIBILITY_PRESET hidden
    RUNTIME_OUTPUT_DIRECTORY ${AUV_WIN64_FMU_ROOT}/${id}/binaries/win64)
  target_link_options(${id} PRIVATE ${AUV_WIN64_LINK_OPTIONS})
endfunction()

foreach(id ${AUV_WIN64_FMUS})
  if(id STREQUAL "Autopilot")
    auv_win64_fmu(Autopilot ${AUV_WIN64_NATIVE_DIR}/src/autopilot_fmu/gen/Autopilot_identity.c
                  auv_ap_fmu_obj auv_autopilot auv_fmi_common m)
  else()
    auv_win64_fmu(${id} ${AUV_WIN64_NATIVE_DIR}/fmu/gen/${id}/${id}_identity.c auv_fmi_obj
                  auv_fmi_common auv_sim auv_solver auv_coeffs auv_model sundials_static auv_libxml2 m)
    target_sources(${id} PRIVATE ${AUV_DEPS_FMU_SOURCES})
  endif()
endforeach()

# The smallest host, as on linux64 (tests/portable): runs each FMU's DLL under Wine.
add_executable(fmu_loadrun ${CMAKE_SOURCE_DIR}/tests/portable/fmu_loadrun.c)
target_include_directories(fmu_loadrun PRIVATE ${CMAKE_SOURCE_DIR}/src/fmi)
target_link_libraries(fmu_loadrun PRIVATE auv_port)
target_link_options(fmu_loadrun PRIVATE ${AUV_WIN64_LINK_OPTIONS})

# How far msvcrt's and mingw-w64's math functions are from glibc's (portable.wine prints it).
add_executable(libm_ulps ${CMAKE_SOURCE_DIR}/tests/portable/libm_ulps.c)
target_link_libraries(libm_ulps PRIVATE auv_port m)
target_link_options(libm_ulps PRIVATE ${AUV_WIN64_LINK_OPTIONS})

# A stand-in gnuplot.exe for portable.wine_fmurun (what fmurun.exe --plot starts), in bin/fake/.
add_executable(fake_gnuplot ${CMAKE_SOURCE_DIR}/tests/portable/fake_gnuplot.c)
target_link_libraries(fake_gnuplot PRIVATE auv_port)
set_target_properties(fake_gnuplot PROPERTIES OUTPUT_NAME gnuplot RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin/fake)
target_link_options(fake_gnuplot PRIVATE ${AUV_WIN64_LINK_OPTIONS})

# The platform checks of the vehicle FMU (tests/portable/fmu_port_check.c), for Wine.
add_executable(fmu_port_check ${CMAKE_SOURCE_DIR}/tests/portable/fmu_port_check.c)
target_include_directories(fmu_port_check PRIVATE ${CMAKE_SOURCE_DIR}/src/fmi)
target_link_libraries(fmu_port_check PRIVATE auv_fmi_common auv_port m)
target_link_options(fmu_port_check PRIVATE ${AUV_WIN64_LINK_OPTIONS})
