# Portability of the shipped linux64 binaries: fmu.elf (tests/fmu) reads their ELF; here they
# are loaded and run in a bare Debian 11 root (portable.debian11, root and debootstrap needed).
add_executable(fmu_loadrun fmu_loadrun.c)
target_include_directories(fmu_loadrun PRIVATE ${CMAKE_SOURCE_DIR}/src/fmi)
if(AUV_PORTABLE_GLIBC AND NOT AUV_SYSTEM_DEPS)
  # Its own program entry: the usual crt1.o asks for __libc_start_main@GLIBC_2.34.
  target_compile_definitions(fmu_loadrun PRIVATE AUV_LOADRUN_OWN_START)
  target_link_options(fmu_loadrun PRIVATE -nostartfiles ${AUV_PORTABLE_LINK_OPTIONS})
  add_test(NAME portable.debian11
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_old_glibc.sh ${AUV_FMU_ROOT}
                   $<TARGET_FILE:fmu_loadrun> ${CMAKE_CURRENT_BINARY_DIR}/debian11)
  set_tests_properties(portable.debian11 PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900
                       LABELS "slow;portable" RUN_SERIAL TRUE)
  if(TARGET fmus)
    add_dependencies(fmu_loadrun fmus)
  endif()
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
