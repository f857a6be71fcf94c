# CMake toolchain file: win64 binaries cross-built with Debian's mingw-w64
# (gcc-mingw-w64-x86-64-posix). Used for the win64 sub-build (fmu/win64) and the
# dependency builds inside it.
set(CMAKE_SYSTEM_NAME Windows)
set(CMAKE_SYSTEM_PROCESSOR x86_64)
set(AUV_MINGW_PREFIX x86_64-w64-mingw32)
find_program(CMAKE_C_COMPILER NAMES ${AUV_MINGW_PREFIX}-gcc-posix ${AUV_MINGW_PREFIX}-gcc REQUIRED)
find_program(CMAKE_RC_COMPILER NAMES ${AUV_MINGW_PREFIX}-windres)
set(CMAKE_FIND_ROOT_PATH /usr/${AUV_MINGW_PREFIX})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
