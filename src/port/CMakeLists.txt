# The portability layer (port.h): the only code that knows POSIX from Windows.
# port_host.c: what only programs use; the FMU binaries link port.c's objects only.
add_library(auv_port STATIC port.c port_args.c port_host.c)
target_include_directories(auv_port PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(auv_port PROPERTIES C_VISIBILITY_PRESET hidden)
if(NOT WIN32)
  find_package(Threads REQUIRED)
  target_link_libraries(auv_port PUBLIC Threads::Threads ${CMAKE_DL_LIBS})
endif()
