# The FMI framework, reusable by every FMU of the project: logging, state machine, status
# functions, URI parsing, serialization envelope, FMU-state blobs (fmi_common, fmi_states);
# every fmi2 and fmi3 entry point once over the table an FMU supplies (fmi2_functions.c,
# fmi3_functions.c, fmi_model.h); and the modelDescription generator core (fmi_mdgen).
add_library(auv_fmi_common STATIC fmi_common.c fmi_states.c)
target_include_directories(auv_fmi_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(auv_fmi_common PUBLIC auv_port)
set_target_properties(auv_fmi_common PROPERTIES C_VISIBILITY_PRESET hidden)
# The FMI 2.0 entry points: compiled into each FMU's objects, which define the table.
add_library(auv_fmi2_functions INTERFACE)
target_sources(auv_fmi2_functions INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/fmi2_functions.c
               ${CMAKE_CURRENT_SOURCE_DIR}/fmi_calls.c)
target_link_libraries(auv_fmi2_functions INTERFACE auv_fmi_common)
# The FMI 3.0 entry points, over the same table: compiled into the FMUs that ship as both.
add_library(auv_fmi3_functions INTERFACE)
target_sources(auv_fmi3_functions INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/fmi3_functions.c
               ${CMAKE_CURRENT_SOURCE_DIR}/fmi_calls.c)
target_link_libraries(auv_fmi3_functions INTERFACE auv_fmi_common)
add_library(auv_fmi_mdgen STATIC fmi_mdgen.c)
target_link_libraries(auv_fmi_mdgen PUBLIC auv_fmi_common)
