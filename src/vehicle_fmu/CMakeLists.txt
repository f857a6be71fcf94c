# The vehicle FMU adapter: the variable table (variables.def), the callbacks it gives the
# framework (src/fmi) and the mapping of values onto the sim (src/sim). The shared objects
# of every vehicle are linked from these objects in fmu/ (add_vehicle_fmu).
if(NOT TARGET auv_coeffs OR NOT TARGET auv_model OR NOT TARGET auv_sim)
  message(STATUS "src/vehicle_fmu: auv_coeffs/auv_model/auv_sim not available; vehicle FMU skipped")
  return()
endif()

add_library(auv_fmi_obj OBJECT instance.c cosim.c modex.c fmu_state.c fmu_run.c fmu_vars.c)
target_include_directories(auv_fmi_obj PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(auv_fmi_obj PUBLIC auv_fmi_common auv_sim auv_solver auv_coeffs auv_model
                      PRIVATE auv_fmi2_functions auv_fmi3_functions)
set_target_properties(auv_fmi_obj PROPERTIES C_VISIBILITY_PRESET hidden)

# mdgen: writes modelDescription.xml + <ID>_identity.c at build time.
add_executable(mdgen mdgen.c fmu_vars.c)
target_include_directories(mdgen PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mdgen PRIVATE auv_fmi_mdgen auv_sim auv_coeffs auv_model)
