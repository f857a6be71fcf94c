# The FMI 2.0 and 3.0 host: libfmurun (lib/) and the fmurun command. It knows FMI from the host side
# only and never links the vehicle model; its tests are tests/harness. The win64 sub-build
# makes fmurun.exe from the same sources (into its bin/, beside share/fmurun/plot_run.gp).
include(GNUInstallDirs)

add_library(fmurun_lib STATIC
  lib/fr_error.c lib/fr_archive.c lib/fr_md.c lib/fr_loader.c lib/fr_instance.c
  lib/fr_backend_fmi2.c lib/fr_backend_fmi3.c
  lib/fr_values.c lib/fr_csv.c lib/fr_input.c lib/fr_output.c lib/fr_model.c lib/fr_run.c
  lib/fr_ssd.c lib/fr_ssp.c lib/fr_system.c
  lib/fr_linelog.c lib/fr_table.c lib/fr_sweep.c)
target_include_directories(fmurun_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(fmurun_lib PUBLIC auv_port auv_libxml2 auv_unzip m)
if(WIN32)
  # mingw-w64's C99 printf and strtod (msvcrt's know no %zu and print %.17g differently)
  target_compile_definitions(fmurun_lib PUBLIC __USE_MINGW_ANSI_STDIO=1)
else()
  find_package(Threads REQUIRED)
  target_link_libraries(fmurun_lib PUBLIC Threads::Threads ${CMAKE_DL_LIBS})
endif()

add_executable(fmurun fmurun.c)
target_link_libraries(fmurun PRIVATE fmurun_lib)
target_compile_definitions(fmurun PRIVATE FMURUN_VERSION="${PROJECT_VERSION}")
if(NOT WIN32)
  # the last place to look for the plot script; fmurun.exe runs elsewhere than the sources
  target_compile_definitions(fmurun PRIVATE FMURUN_PLOT_SCRIPT_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/plot_run.gp")
endif()
set_target_properties(fmurun PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(WIN32)
  # static libgcc and winpthreads, as for the FMU DLLs: fmurun.exe imports Windows system DLLs only
  target_link_options(fmurun PRIVATE -static -static-libgcc)
endif()
# fmurun looks for <bin>/../share/fmurun/plot_run.gp: the same layout in the build tree and installed.
configure_file(plot_run.gp ${CMAKE_BINARY_DIR}/share/fmurun/plot_run.gp COPYONLY)
install(TARGETS fmurun RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES plot_run.gp DESTINATION ${CMAKE_INSTALL_DATADIR}/fmurun)
