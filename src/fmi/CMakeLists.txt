# Generic FMI plumbing, reusable by every FMU of the project (notes/fmi-for-autopilot.md):
# logging, state machine, status functions, URI parsing, serialization envelope, FMU-state
# blobs (fmi_states.c); and the generator core with the generators' shared driver steps.
add_library(auv_fmi_common STATIC fmi_common.c fmi_states.c)
target_include_directories(auv_fmi_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(auv_fmi_common PUBLIC auv_port)
set_target_properties(auv_fmi_common PROPERTIES C_VISIBILITY_PRESET hidden)
add_library(auv_fmi_mdgen STATIC fmi_mdgen.c)
target_link_libraries(auv_fmi_mdgen PUBLIC auv_fmi_common)

if(NOT TARGET auv_coeffs OR NOT TARGET auv_model)
  message(STATUS "src/fmi: auv_coeffs/auv_model not available yet; vehicle FMU skipped")
  return()
endif()

# The vehicle FMU's objects, shared by every vehicle's shared object (fmu/).
add_library(auv_fmi_obj OBJECT instance.c cosim.c modex.c fmu_state.c fmu_run.c fmu_vars.c)
target_include_directories(auv_fmi_obj PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(auv_fmi_obj PUBLIC auv_fmi_common auv_solver auv_coeffs auv_model)
set_target_properties(auv_fmi_obj PROPERTIES C_VISIBILITY_PRESET hidden)

# mdgen: writes modelDescription.xml + <ID>_identity.c at build time.
add_executable(mdgen mdgen.c fmu_vars.c)
target_include_directories(mdgen PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mdgen PRIVATE auv_fmi_mdgen auv_coeffs auv_model)
