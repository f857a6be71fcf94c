# The libraries that go inside the FMU binaries: SUNDIALS (CVODE) and libxml2, built from
# Debian 12's source packages as optimised, position-independent static libraries.
# Defines the targets sundials_static and auv_libxml2, and AUV_DEPS_IDENTITY (what went in,
# for the GUID and the documentation). The win64 sub-build also builds zlib and minizip from
# their Debian 12 source packages for fmurun.exe (targets auv_zlib and auv_minizip); a build
# that starts the sub-build (AUV_WIN64) fetches their sources as well.
#
#   -DAUV_DEPS_SOURCES=DIR  take the source packages (.dsc + tarballs) from DIR, no download
#   -DAUV_SYSTEM_DEPS=ON    link the system's libsundials-dev and libxml2-dev instead
#
# Sources are downloaded with fmu/deps/apt-source.sh (a private apt state) and unpacked
# with dpkg-source, which applies Debian's patches. The libraries are built at configure
# time, once per build folder; a stamp holding the versions and flags decides a rebuild.

option(AUV_SYSTEM_DEPS
  "Link the system's SUNDIALS and libxml2 instead of building them from source. Costs speed \
(Debian 12's SUNDIALS is built without optimisation: the FMU runs about 2x slower) and \
portability (the FMU then needs the host's libxml2.so.2, ICU, lzma and zlib, and the build \
machine's glibc)" OFF)
set(AUV_DEPS_SOURCES "" CACHE PATH
  "Folder with the Debian source packages of sundials and libxml2 (.dsc, .orig.tar.*, .debian.tar.*), for offline builds")
set(AUV_DEPS_PACKAGES "sundials;libxml2" CACHE STRING "Debian source packages built into the FMUs")
# Debian 12 builds libminizip-dev from the source package minizip (zlib's contrib/minizip
# 1.1 with Debian's fixes), not from zlib's own contrib/ copy: the same code as the linux64
# fmurun links.
set(AUV_DEPS_HOST_PACKAGES "zlib;minizip" CACHE STRING
  "Debian source packages of the win64 fmurun.exe (zlib, minizip)")
set(_auv_fetch ${AUV_DEPS_PACKAGES})
if(WIN32 OR AUV_WIN64)
  list(APPEND _auv_fetch ${AUV_DEPS_HOST_PACKAGES})
endif()

find_package(Threads REQUIRED)
set(_deps_dir ${CMAKE_BINARY_DIR}/_deps)

if(AUV_SYSTEM_DEPS)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(AUV_SYS_LIBXML2 REQUIRED IMPORTED_TARGET libxml-2.0)
  add_library(auv_libxml2 INTERFACE)
  target_link_libraries(auv_libxml2 INTERFACE PkgConfig::AUV_SYS_LIBXML2)
  set(_libs "")
  foreach(l cvode sunlinsoldense sunmatrixdense sunnonlinsolnewton sunnonlinsolfixedpoint nvecserial)
    find_library(AUV_SYS_SUNDIALS_${l} NAMES libsundials_${l}.a REQUIRED)
    list(APPEND _libs ${AUV_SYS_SUNDIALS_${l}})
  endforeach()
  find_library(AUV_SYS_SUNDIALS_generic NAMES libsundials_generic.a)
  if(AUV_SYS_SUNDIALS_generic)
    list(APPEND _libs ${AUV_SYS_SUNDIALS_generic})
  endif()
  add_library(sundials_static INTERFACE)
  target_link_libraries(sundials_static INTERFACE ${_libs} m)
  set(AUV_DEPS_FMU_SOURCES "")
  set(AUV_DEPS_LICENSES "")
  set(AUV_FMUS_PORTABLE OFF) # the FMUs need the system's libraries
  set(AUV_DEPS_IDENTITY "system libraries: libxml2 ${AUV_SYS_LIBXML2_VERSION}, SUNDIALS (libsundials-dev)")
  # CVODE's private headers, for exact FMU states (src/solver/integ_snapshot.c): those of the
  # Debian source package of exactly the installed libsundials-dev (downloaded like the
  # sources above, or from -DAUV_DEPS_SOURCES), unpacked only. Without them FMU states
  # restart CVODE.
  set(AUV_SUNDIALS_SOURCE_DIR "" CACHE INTERNAL "")
  execute_process(COMMAND dpkg-query -W "-f=\${Version}" libsundials-dev
                  OUTPUT_VARIABLE _sysver RESULT_VARIABLE _rc ERROR_QUIET)
  set(_dl ${_deps_dir}/download)
  if(AUV_DEPS_SOURCES)
    set(_dl ${AUV_DEPS_SOURCES})
  endif()
  set(_dsc ${_dl}/sundials_${_sysver}.dsc)
  if(_rc EQUAL 0 AND NOT EXISTS ${_dsc} AND NOT AUV_DEPS_SOURCES)
    execute_process(COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/apt-source.sh ${_dl} sundials
                    RESULT_VARIABLE _dl_rc OUTPUT_QUIET ERROR_QUIET)
  endif()
  find_program(AUV_DPKG_SOURCE dpkg-source)
  if(_rc EQUAL 0 AND EXISTS ${_dsc} AND AUV_DPKG_SOURCE)
    set(_src ${_deps_dir}/src/sundials)
    if(NOT EXISTS ${_src}/src/cvode/cvode_impl.h)
      file(REMOVE_RECURSE ${_src})
      file(MAKE_DIRECTORY ${_deps_dir}/src)
      execute_process(COMMAND ${AUV_DPKG_SOURCE} --no-check -x ${_dsc} ${_src}
                      RESULT_VARIABLE _x_rc OUTPUT_QUIET ERROR_QUIET)
    endif()
    if(EXISTS ${_src}/src/cvode/cvode_impl.h)
      set(AUV_SUNDIALS_SOURCE_DIR ${_src} CACHE INTERNAL "")
    endif()
  else()
    message(STATUS "deps: no source package sundials ${_sysver} (the installed libsundials-dev) "
      "for CVODE's private headers")
  endif()
  return()
endif()

# --- 1. the source packages ------------------------------------------------------------
set(_dl ${_deps_dir}/download)
if(AUV_DEPS_SOURCES)
  set(_dl ${AUV_DEPS_SOURCES})
endif()
function(_auv_find_dsc pkg out)
  file(GLOB _dsc ${_dl}/${pkg}_*.dsc)
  list(SORT _dsc)
  list(LENGTH _dsc _n)
  if(_n GREATER 0)
    list(GET _dsc -1 _d)
    set(${out} ${_d} PARENT_SCOPE)
  else()
    set(${out} "" PARENT_SCOPE)
  endif()
endfunction()

# _auv_missing_dscs(OUT): the packages to fetch (_auv_fetch) with no .dsc in the folder.
function(_auv_missing_dscs out)
  set(m "")
  foreach(pkg ${_auv_fetch})
    _auv_find_dsc(${pkg} _dsc)
    if(NOT _dsc)
      list(APPEND m ${pkg})
    endif()
  endforeach()
  set(${out} "${m}" PARENT_SCOPE)
endfunction()

_auv_missing_dscs(_missing)
if(_missing AND NOT AUV_DEPS_SOURCES)
  message(STATUS "deps: downloading the Debian source packages ${_missing}")
  execute_process(
    COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/apt-source.sh ${_dl} ${_missing}
    RESULT_VARIABLE _rc ERROR_VARIABLE _err)
  if(NOT _rc EQUAL 0)
    set(_why "${_err}")
  endif()
  _auv_missing_dscs(_missing)
endif()
set(_missing_fmu ${_missing})
list(REMOVE_ITEM _missing_fmu ${AUV_DEPS_HOST_PACKAGES})
if(_missing AND NOT _missing_fmu)
  string(REPLACE ";" " " _m "${_missing}")
  message(FATAL_ERROR
    "deps: the Debian source packages '${_m}' are not in ${_dl}${_why}\n"
    "The win64 host fmurun.exe is built from Debian 12's source packages zlib and minizip. "
    "Either fetch them into that folder ('bash fmu/deps/apt-source.sh ${_dl} ${_m}' on a "
    "machine that reaches a Debian mirror), or configure without -DAUV_DEPS_SOURCES (the "
    "build downloads them), or with -DAUV_WIN64=OFF (no win64 binaries at all).")
elseif(_missing)
  string(REPLACE ";" " " _m "${_missing}")
  message(FATAL_ERROR
    "deps: the Debian source packages '${_m}' are not available${_why}\n"
    "The FMUs carry SUNDIALS (CVODE) and libxml2 built from Debian 12's source packages. "
    "Either:\n"
    "  - build on a Debian 12 machine whose apt reaches a Debian mirror (the build then "
    "downloads them itself, without changing the apt setup), or\n"
    "  - on such a machine run 'bash fmu/deps/apt-source.sh DIR ${_m}' (or 'apt-get source "
    "--download-only ${_m}' with deb-src enabled), copy DIR here and configure with "
    "-DAUV_DEPS_SOURCES=DIR, or\n"
    "  - configure with -DAUV_SYSTEM_DEPS=ON to link the system's libsundials-dev and "
    "libxml2-dev (slower and not portable).")
endif()

# --- 2. unpack, configure, build, install (once per build folder) ----------------------
find_program(AUV_DPKG_SOURCE dpkg-source)
if(NOT AUV_DPKG_SOURCE)
  message(FATAL_ERROR "deps: dpkg-source not found (Debian package dpkg-dev, part of build-essential)")
endif()

# Flags of the dependency builds: CMake's Release optimisation (-O3), PIC, no -ffast-math and
# no -march; the same glibc symbol pinning as our own code.
set(AUV_DEPS_C_FLAGS "${AUV_PORTABLE_C_FLAGS}")
if(WIN32)
  # libxml2's headers mark its API dllexport unless told the library is static: without
  # this every FMU DLL would export all of libxml2.
  set(AUV_DEPS_C_FLAGS "${AUV_DEPS_C_FLAGS} -DLIBXML_STATIC")
endif()
set(_prefix ${_deps_dir}/install)
set(AUV_DEPS_IDENTITY "")

function(_auv_run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "deps: ${what} failed (${rc}):\n${out}")
  endif()
endfunction()

# _auv_unpack_dep(PKG DSC): DSC unpacked into _deps/src/PKG (Debian's patches applied), once
# per version of the .dsc; for sources our own build compiles (minizip).
function(_auv_unpack_dep pkg dsc)
  file(SHA256 ${dsc} _dsc_sha)
  set(_stamp ${_deps_dir}/${pkg}.unpacked)
  set(_src ${_deps_dir}/src/${pkg})
  if(EXISTS ${_stamp} AND EXISTS ${_src})
    file(READ ${_stamp} _old)
    if(_old STREQUAL _dsc_sha)
      return()
    endif()
  endif()
  file(REMOVE_RECURSE ${_src})
  file(MAKE_DIRECTORY ${_deps_dir}/src)
  _auv_run("dpkg-source -x ${dsc}" ${AUV_DPKG_SOURCE} --no-check -x ${dsc} ${_src})
  file(WRITE ${_stamp} "${_dsc_sha}")
endfunction()

# auv_build_dep(PKG DSC CMAKE_ARGS...): unpack DSC and build it with CMake into _prefix.
function(_auv_build_dep pkg dsc)
  file(STRINGS ${dsc} _verline REGEX "^Version: ")
  string(REPLACE "Version: " "" _ver "${_verline}")
  file(SHA256 ${dsc} _dsc_sha)
  set(_key "${pkg} ${_ver} ${_dsc_sha} ${CMAKE_TOOLCHAIN_FILE} ${CMAKE_C_COMPILER} ${CMAKE_C_COMPILER_VERSION} ${AUV_DEPS_C_FLAGS} ${ARGN}")
  set(_stamp ${_deps_dir}/${pkg}.stamp)
  set(AUV_DEPS_IDENTITY "${AUV_DEPS_IDENTITY}${pkg} ${_ver} (Debian source package, -O3 -fPIC, static); " PARENT_SCOPE)
  set(AUV_DEP_${pkg}_VERSION ${_ver} PARENT_SCOPE)
  if(EXISTS ${_stamp})
    file(READ ${_stamp} _old)
    if(_old STREQUAL _key)
      return()
    endif()
  endif()
  message(STATUS "deps: building ${pkg} ${_ver} from its Debian source package")
  set(_src ${_deps_dir}/src/${pkg})
  set(_bld ${_deps_dir}/build/${pkg})
  file(REMOVE_RECURSE ${_src} ${_bld})
  file(MAKE_DIRECTORY ${_deps_dir}/src)
  _auv_run("dpkg-source -x ${dsc}" ${AUV_DPKG_SOURCE} --no-check -x ${dsc} ${_src})
  include(ProcessorCount)
  ProcessorCount(_ncpu)
  if(_ncpu LESS 1)
    set(_ncpu 1)
  endif()
  set(_cross "")
  if(CMAKE_TOOLCHAIN_FILE)
    # the win64 sub-build: the same source packages, cross-compiled
    set(_cross -DCMAKE_TOOLCHAIN_FILE=${CMAKE_TOOLCHAIN_FILE})
  endif()
  _auv_run("configure ${pkg}" ${CMAKE_COMMAND} -S ${_src} -B ${_bld} -G ${CMAKE_GENERATOR}
    ${_cross} -DCMAKE_C_COMPILER=${CMAKE_C_COMPILER} -DCMAKE_BUILD_TYPE=Release
    "-DCMAKE_C_FLAGS=${AUV_DEPS_C_FLAGS}" "-DCMAKE_C_FLAGS_RELEASE=-O3 -DNDEBUG"
    -DCMAKE_POSITION_INDEPENDENT_CODE=ON -DCMAKE_INSTALL_PREFIX=${_prefix}
    -DCMAKE_INSTALL_LIBDIR=lib -DBUILD_SHARED_LIBS=OFF ${ARGN})
  _auv_run("build ${pkg}" ${CMAKE_COMMAND} --build ${_bld} --parallel ${_ncpu})
  _auv_run("install ${pkg}" ${CMAKE_COMMAND} --install ${_bld})
  file(REMOVE_RECURSE ${_bld})
  file(WRITE ${_stamp} "${_key}")
endfunction()

_auv_find_dsc(sundials _sundials_dsc)
_auv_build_dep(sundials ${_sundials_dsc}
  -DBUILD_STATIC_LIBS=ON -DBUILD_ARKODE=OFF -DBUILD_CVODES=OFF -DBUILD_IDA=OFF
  -DBUILD_IDAS=OFF -DBUILD_KINSOL=OFF -DBUILD_CVODE=ON -DEXAMPLES_ENABLE_C=OFF
  -DEXAMPLES_ENABLE_CXX=OFF -DEXAMPLES_INSTALL=OFF -DBUILD_FORTRAN_MODULE_INTERFACE=OFF
  -DENABLE_MPI=OFF -DENABLE_OPENMP=OFF -DENABLE_PTHREAD=OFF -DENABLE_KLU=OFF
  -DENABLE_LAPACK=OFF -DSUNDIALS_INDEX_SIZE=64 -DSUNDIALS_PRECISION=double)
_auv_find_dsc(libxml2 _libxml2_dsc)
# Parser and XSD validation only: no ICU, iconv, lzma, zlib, HTTP, FTP, modules or programs.
_auv_build_dep(libxml2 ${_libxml2_dsc}
  -DLIBXML2_WITH_ICU=OFF -DLIBXML2_WITH_ICONV=OFF -DLIBXML2_WITH_LZMA=OFF
  -DLIBXML2_WITH_ZLIB=OFF -DLIBXML2_WITH_HTTP=OFF -DLIBXML2_WITH_FTP=OFF
  -DLIBXML2_WITH_MODULES=OFF -DLIBXML2_WITH_PROGRAMS=OFF -DLIBXML2_WITH_PYTHON=OFF
  -DLIBXML2_WITH_TESTS=OFF -DLIBXML2_WITH_CATALOG=OFF -DLIBXML2_WITH_DEBUG=OFF
  -DLIBXML2_WITH_DOCB=OFF -DLIBXML2_WITH_HTML=OFF -DLIBXML2_WITH_C14N=OFF
  -DLIBXML2_WITH_LEGACY=OFF -DLIBXML2_WITH_SCHEMATRON=OFF -DLIBXML2_WITH_XINCLUDE=OFF
  -DLIBXML2_WITH_XPTR=OFF -DLIBXML2_WITH_WRITER=OFF -DLIBXML2_WITH_READER=OFF
  -DLIBXML2_WITH_THREADS=ON -DLIBXML2_WITH_SCHEMAS=ON -DLIBXML2_WITH_REGEXPS=ON
  -DLIBXML2_WITH_PATTERN=ON -DLIBXML2_WITH_TREE=ON -DLIBXML2_WITH_XPATH=ON)

if(WIN32)
  # fmurun.exe: zlib and minizip's reader (unzip.c, ioapi.c: fmurun never writes archives),
  # compiled below as static libraries like our code. zlib's own CMake build cannot be
  # used: it always makes the DLL too, from win32/zlib1.rc, which Debian's tarball lacks.
  foreach(pkg zlib minizip)
    _auv_find_dsc(${pkg} _dsc)
    file(STRINGS ${_dsc} _verline REGEX "^Version: ")
    string(REPLACE "Version: " "" AUV_DEP_${pkg}_VERSION "${_verline}")
    _auv_unpack_dep(${pkg} ${_dsc})
  endforeach()
endif()

# --- 3. the targets ----------------------------------------------------------------------
set(_libs "")
foreach(l cvode sunlinsoldense sunmatrixdense sunnonlinsolnewton sunnonlinsolfixedpoint nvecserial generic)
  if(EXISTS ${_prefix}/lib/libsundials_${l}.a)
    list(APPEND _libs ${_prefix}/lib/libsundials_${l}.a)
  elseif(NOT l STREQUAL "generic")
    message(FATAL_ERROR "deps: ${_prefix}/lib/libsundials_${l}.a was not built")
  endif()
endforeach()
add_library(sundials_static INTERFACE)
target_include_directories(sundials_static SYSTEM BEFORE INTERFACE ${_prefix}/include)
target_link_libraries(sundials_static INTERFACE ${_libs} m)

add_library(auv_libxml2 INTERFACE)
target_include_directories(auv_libxml2 SYSTEM BEFORE INTERFACE ${_prefix}/include/libxml2)
target_link_libraries(auv_libxml2 INTERFACE ${_prefix}/lib/libxml2.a Threads::Threads m)
target_compile_definitions(auv_libxml2 INTERFACE LIBXML_STATIC)

if(WIN32)
  set(_z ${_deps_dir}/src/zlib)
  set(_zsrc "")
  foreach(f adler32 compress crc32 deflate gzclose gzlib gzread gzwrite infback inffast inflate
          inftrees trees uncompr zutil)
    list(APPEND _zsrc ${_z}/${f}.c)
  endforeach()
  add_library(auv_zlib STATIC ${_zsrc})
  target_include_directories(auv_zlib SYSTEM BEFORE PUBLIC ${_z})
  set(_mz ${_deps_dir}/src/minizip)
  add_library(auv_minizip STATIC ${_mz}/unzip.c ${_mz}/ioapi.c)
  target_include_directories(auv_minizip SYSTEM PUBLIC ${_mz})
  target_link_libraries(auv_minizip PUBLIC auv_zlib)
  # third-party code: its warnings are not ours to fix; the _POSIX_C_SOURCE of our build
  # would hide what zlib's gz*.c need from mingw-w64's headers
  foreach(t auv_zlib auv_minizip)
    target_compile_options(${t} PRIVATE -w -U_POSIX_C_SOURCE)
    set_target_properties(${t} PROPERTIES C_EXTENSIONS ON)
  endforeach()
  add_library(auv_unzip ALIAS auv_minizip)
  set(AUV_HOST_DEPS_IDENTITY "zlib ${AUV_DEP_zlib_VERSION}, minizip ${AUV_DEP_minizip_VERSION} (Debian source packages, -O3, static)")
  message(STATUS "deps: fmurun.exe: ${AUV_HOST_DEPS_IDENTITY}")
endif()

# The FMUs carry their dependencies; with the glibc pinning they load on glibc >= 2.28.
set(AUV_FMUS_PORTABLE ${AUV_GLIBC_PINNED})

# Linked into every FMU that carries libxml2: releases it when the FMU is unloaded.
set(AUV_DEPS_FMU_SOURCES ${CMAKE_CURRENT_LIST_DIR}/private_libxml2.c)

# Their licences travel with every FMU that carries them (documentation/licenses/).
set(AUV_DEPS_LICENSES ${_deps_dir}/src/sundials/LICENSE ${_deps_dir}/src/libxml2/Copyright)

# The source folders stay for code that needs CVODE's internal headers.
set(AUV_SUNDIALS_SOURCE_DIR ${_deps_dir}/src/sundials CACHE INTERNAL "")
string(STRIP "${AUV_DEPS_IDENTITY}" AUV_DEPS_IDENTITY)
string(REGEX REPLACE ";$" "" AUV_DEPS_IDENTITY "${AUV_DEPS_IDENTITY}")
message(STATUS "deps: ${AUV_DEPS_IDENTITY}")
