# The FMI 2.0 and 3.0 host: libfmurun (lib/) and the fmurun command. It knows FMI from the host side
# only and never links the vehicle model; its tests are tests/harness.
include(GNUInstallDirs)

add_library(fmurun_lib STATIC
  lib/fr_error.c lib/fr_archive.c lib/fr_md.c lib/fr_loader.c lib/fr_instance.c
  lib/fr_backend_fmi2.c lib/fr_backend_fmi3.c
  lib/fr_values.c lib/fr_csv.c lib/fr_input.c lib/fr_output.c lib/fr_model.c lib/fr_run.c
  lib/fr_ssd.c lib/fr_ssp.c lib/fr_system.c
  lib/fr_linelog.c lib/fr_table.c lib/fr_sweep.c)
find_package(Threads REQUIRED)
target_include_directories(fmurun_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/lib ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(fmurun_lib PUBLIC auv_port auv_libxml2 PkgConfig::MINIZIP ZLIB::ZLIB Threads::Threads ${CMAKE_DL_LIBS} m)

add_executable(fmurun fmurun.c)
target_link_libraries(fmurun PRIVATE fmurun_lib)
target_compile_definitions(fmurun PRIVATE FMURUN_VERSION="${PROJECT_VERSION}"
  FMURUN_PLOT_SCRIPT_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/plot_run.gp")
set_target_properties(fmurun PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# fmurun looks for <bin>/../share/fmurun/plot_run.gp: the same layout in the build tree and installed.
configure_file(plot_run.gp ${CMAKE_BINARY_DIR}/share/fmurun/plot_run.gp COPYONLY)
install(TARGETS fmurun RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES plot_run.gp DESTINATION ${CMAKE_INSTALL_DATADIR}/fmurun)
