# The win64 half of every FMU: binaries/win64/<id>.dll beside binaries/linux64/<id>.so.
# The DLLs come from a sub-build of this source tree with the mingw-w64 toolchain
# (fmu/deps/mingw-w64-x86_64.cmake, the build folder's win64/), which cross-builds SUNDIALS
# and libxml2 from the same Debian source packages, links them statically and writes each
# DLL straight into the FMU tree, so fmuzip packs both platforms into one .fmu. The DLLs are
# given the identity files (GUID) this build generates: one modelDescription.xml, one GUID
# for both binaries, which covers the inputs of both builds (AUV_WIN64_IDENTITY). The same
# sub-build makes the Windows host, build/win64/bin/fmurun.exe (with zlib and minizip from
# their Debian source packages), and the Windows test programs.
#
#   -DAUV_WIN64=OFF   linux64 binaries only (default where x86_64-w64-mingw32-gcc is missing)
find_program(AUV_MINGW_CC NAMES x86_64-w64-mingw32-gcc-posix x86_64-w64-mingw32-gcc)
set(_win64_default OFF)
if(AUV_MINGW_CC AND NOT AUV_SYSTEM_DEPS AND NOT AUV_SANITIZE AND NOT AUV_FUZZ
   AND NOT CMAKE_C_FLAGS MATCHES "-fsanitize")
  set(_win64_default ON)
endif()
option(AUV_WIN64 "Cross-build win64 DLLs into every FMU with mingw-w64 (gcc-mingw-w64-x86-64-posix)" ${_win64_default})
set(AUV_WIN64_IDENTITY "")
set(AUV_WIN64_ROOT ${CMAKE_BINARY_DIR}/win64)
if(AUV_WIN64 AND NOT AUV_MINGW_CC)
  message(FATAL_ERROR "AUV_WIN64=ON needs x86_64-w64-mingw32-gcc (Debian package gcc-mingw-w64-x86-64-posix)")
elseif(AUV_WIN64)
  execute_process(COMMAND ${AUV_MINGW_CC} -dumpversion OUTPUT_VARIABLE _v
                  OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "win64: ${AUV_MINGW_CC} -dumpversion failed")
  endif()
  set(AUV_WIN64_IDENTITY "win64: mingw-w64 gcc ${_v} -O3, static SUNDIALS, libxml2, libgcc, winpthreads")
  message(STATUS "win64: FMUs carry binaries/win64 as well (${AUV_MINGW_CC} ${_v})")
elseif(NOT AUV_MINGW_CC)
  message(STATUS "win64: x86_64-w64-mingw32-gcc not found (Debian package gcc-mingw-w64-x86-64-posix); FMUs carry binaries/linux64 only")
else()
  message(STATUS "win64: off (AUV_WIN64=OFF, or a sanitizer, fuzzing or system-dependency build); FMUs carry binaries/linux64 only")
endif()

# auv_win64_pack_deps(ID OUT): what packing ID.fmu waits for (nothing without AUV_WIN64).
function(auv_win64_pack_deps id out)
  if(AUV_WIN64)
    set(${out} auv_win64 ${CMAKE_BINARY_DIR}/fmu/${id}/binaries/win64/${id}.dll PARENT_SCOPE)
  else()
    set(${out} "" PARENT_SCOPE)
  endif()
endfunction()

# auv_win64_subbuild(): the sub-build, once every FMU's identity target exists.
function(auv_win64_subbuild)
  if(NOT AUV_WIN64)
    return()
  endif()
  include(ExternalProject)
  set(_dl ${CMAKE_BINARY_DIR}/_deps/download)
  if(AUV_DEPS_SOURCES)
    set(_dl ${AUV_DEPS_SOURCES})
  endif()
  set(_ids "")
  set(_dlls "")
  foreach(id REMUS100 NPSAUV2 Autopilot)
    if(TARGET ${id})
      list(APPEND _ids ${id})
      list(APPEND _dlls ${CMAKE_BINARY_DIR}/fmu/${id}/binaries/win64/${id}.dll)
    endif()
  endforeach()
  string(REPLACE ";" "|" _idlist "${_ids}")
  ExternalProject_Add(auv_win64
    SOURCE_DIR ${CMAKE_SOURCE_DIR}
    BINARY_DIR ${AUV_WIN64_ROOT}
    LIST_SEPARATOR |
    CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${CMAKE_SOURCE_DIR}/fmu/deps/mingw-w64-x86_64.cmake
               -DCMAKE_BUILD_TYPE=Release -DAUV_WIN64_SUBBUILD=ON
               -DAUV_DEPS_SOURCES=${_dl} -DAUV_WIN64_FMU_ROOT=${CMAKE_BINARY_DIR}/fmu
               -DAUV_WIN64_NATIVE_DIR=${CMAKE_BINARY_DIR} -DAUV_WIN64_FMUS=${_idlist}
    BUILD_ALWAYS ON
    INSTALL_COMMAND ""
    BUILD_BYPRODUCTS ${_dlls} ${AUV_WIN64_ROOT}/bin/fmu_loadrun.exe ${AUV_WIN64_ROOT}/bin/libm_ulps.exe
                     ${AUV_WIN64_ROOT}/bin/fmu_port_check.exe ${AUV_WIN64_ROOT}/bin/fmurun.exe
                     ${AUV_WIN64_ROOT}/bin/fake/gnuplot.exe
    DEPENDS ${_ids}
    USES_TERMINAL_CONFIGURE OFF)
  # fmurun.exe with its plot script in the layout it looks for, one file to copy to Windows.
  set(_zip ${CMAKE_BINARY_DIR}/fmurun-${PROJECT_VERSION}-win64.zip)
  add_custom_command(OUTPUT ${_zip}
    COMMAND ${CMAKE_COMMAND} -E tar cf ${_zip} --format=zip bin/fmurun.exe share/fmurun/plot_run.gp
    WORKING_DIRECTORY ${AUV_WIN64_ROOT}
    DEPENDS auv_win64 ${AUV_WIN64_ROOT}/bin/fmurun.exe
    COMMENT "fmurun-${PROJECT_VERSION}-win64.zip")
  add_custom_target(fmurun_win64_zip ALL DEPENDS ${_zip})
endfunction()
