# Portability of the shipped linux64 binaries: fmu.elf (tests/fmu) reads their ELF; here they
# are loaded and run in a bare Debian 11 root (portable.debian11, root and debootstrap needed).
add_executable(fmu_loadrun fmu_loadrun.c)
target_include_directories(fmu_loadrun PRIVATE ${CMAKE_SOURCE_DIR}/src/fmi)
if(AUV_FMUS_PORTABLE)
  # Its own program entry: the usual crt1.o asks for __libc_start_main@GLIBC_2.34.
  target_compile_definitions(fmu_loadrun PRIVATE AUV_LOADRUN_OWN_START)
  target_link_options(fmu_loadrun PRIVATE -nostartfiles ${AUV_PORTABLE_LINK_OPTIONS})
  add_test(NAME portable.debian11
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_old_glibc.sh ${AUV_FMU_ROOT}
                   $<TARGET_FILE:fmu_loadrun> ${CMAKE_CURRENT_BINARY_DIR}/debian11)
  set_tests_properties(portable.debian11 PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900
                       LABELS "slow;portable" RUN_SERIAL TRUE)
endif()
target_link_libraries(fmu_loadrun PRIVATE auv_port)

# portable.wine: the win64 DLLs of every .fmu run under Wine by the cross-built fmu_loadrun.exe
# (fmu/win64), compared with the linux64 run; skipped where Wine or mingw-w64 is missing.
add_executable(libm_ulps libm_ulps.c)
target_link_libraries(libm_ulps PRIVATE auv_port m)
set(_win64_bin "")
if(AUV_WIN64)
  set(_win64_bin ${AUV_WIN64_ROOT}/bin)
endif()
add_test(NAME portable.wine
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_wine.sh ${AUV_FMU_ROOT}
                 $<TARGET_FILE:fmu_loadrun> $<TARGET_FILE:libm_ulps> "${_win64_bin}"
                 ${CMAKE_CURRENT_BINARY_DIR}/wine)
set_tests_properties(portable.wine PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
                     LABELS "portable;wine" RESOURCE_LOCK wine)
if(TARGET fmus)
  add_dependencies(fmu_loadrun fmus)
endif()

# fmu.port_checks / portable.wine_fmu: resource-location spellings, CRLF files, FMU states,
# bad input and threads, by the same program on linux64 and (under Wine) on win64.
add_executable(fmu_port_check fmu_port_check.c)
target_include_directories(fmu_port_check PRIVATE ${CMAKE_SOURCE_DIR}/src/fmi)
target_link_libraries(fmu_port_check PRIVATE auv_fmi_common auv_port m)
if(TARGET fmus)
  add_dependencies(fmu_port_check fmus)
endif()
add_test(NAME fmu.port_checks
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_port_check.sh ${AUV_FMU_ROOT}
                 $<TARGET_FILE:fmu_port_check> "" ${CMAKE_CURRENT_BINARY_DIR}/port_linux64)
add_test(NAME portable.wine_fmu
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_port_check.sh ${AUV_FMU_ROOT}
                 "${_win64_bin}" wine ${CMAKE_CURRENT_BINARY_DIR}/port_win64)
set_tests_properties(fmu.port_checks portable.wine_fmu PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
set_tests_properties(portable.wine_fmu PROPERTIES LABELS "portable;wine" RESOURCE_LOCK wine)

# portable.wine_fmurun: the win64 fmurun.exe under Wine (the default manoeuvre, CRLF files
# in a non-ASCII folder, bad input) against the linux64 fmurun; portable.fmurun_pe: what
# fmurun.exe imports (no Wine needed).
add_test(NAME portable.wine_fmurun
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_wine_fmurun.sh ${AUV_FMU_ROOT} $<TARGET_FILE:fmurun>
                 "${_win64_bin}" ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/wine_fmurun
                 ${CMAKE_BINARY_DIR}/fmurun-${PROJECT_VERSION}-win64.zip -- ${AUV_DEMO_ARGS})
set_tests_properties(portable.wine_fmurun PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600
                     LABELS "portable;wine" RESOURCE_LOCK wine)
if(AUV_WIN64)
  find_program(AUV_MINGW_OBJDUMP x86_64-w64-mingw32-objdump)
  add_test(NAME portable.fmurun_pe COMMAND ${CMAKE_COMMAND} -DEXE=${_win64_bin}/fmurun.exe
           -DOBJDUMP=${AUV_MINGW_OBJDUMP} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exe_pe.cmake)
  set_tests_properties(portable.fmurun_pe PROPERTIES LABELS portable)
endif()
