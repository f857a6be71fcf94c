# AUV_PORTABLE_C_FLAGS: compiler flags that make a linux64 binary ask for no glibc symbol
# version newer than GLIBC_2.28 (RHEL 8, Debian 10, Ubuntu 18.04 and later). Set for every
# C file of the build and passed to the dependency builds.
option(AUV_PORTABLE_GLIBC "Pin glibc symbol versions to GLIBC_2.28 (linux64 FMUs that load on older distributions)" ON)
set(AUV_PORTABLE_C_FLAGS "")
set(AUV_GLIBC_PINNED OFF) # the pinning in effect (the option, on x86_64 Linux, not sanitized)
set(AUV_PORTABLE_SOURCES "")
set(AUV_PORTABLE_LINK_OPTIONS "")
if(AUV_SANITIZE OR CMAKE_C_FLAGS MATCHES "-fsanitize")
  # Sanitizer runtimes interpose glibc by name; those builds are never shipped.
  set(AUV_PORTABLE_GLIBC OFF)
endif()
if(AUV_PORTABLE_GLIBC AND CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(AUV_GLIBC_PINNED ON)
  set(AUV_PORTABLE_C_FLAGS "-include ${CMAKE_CURRENT_LIST_DIR}/glibc_2_28.h")
  add_compile_options(-include ${CMAKE_CURRENT_LIST_DIR}/glibc_2_28.h)
  # Linked into each FMU: stat64 for glibc < 2.33.
  set(AUV_PORTABLE_SOURCES ${CMAKE_CURRENT_LIST_DIR}/glibc_compat.c)
  # Before glibc 2.34 the pthread and dl functions live in libpthread and libdl: name them,
  # so a host that links neither still loads the FMU (on newer glibc they are empty stubs).
  set(AUV_PORTABLE_LINK_OPTIONS -Wl,--push-state,--no-as-needed -l:libpthread.so.0
      -l:libdl.so.2 -Wl,--pop-state)
endif()

# auv_portable_fmu(TARGET): what every FMU shared object needs to load on older glibc.
function(auv_portable_fmu tgt)
  if(AUV_PORTABLE_SOURCES)
    target_sources(${tgt} PRIVATE ${AUV_PORTABLE_SOURCES})
  endif()
  target_link_options(${tgt} PRIVATE ${AUV_PORTABLE_LINK_OPTIONS} -static-libgcc)
endfunction()
