# One vehicle in time, below FMI (vehicle_sim.h): parameters, sea, inputs with limits, the
# integrator's restart and stop policy, outputs. The vehicle FMU adapts it; benchmarks and
# tests may drive it directly.
add_library(auv_sim STATIC vehicle_sim.c)
target_include_directories(auv_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(auv_sim PUBLIC auv_solver auv_model)
set_target_properties(auv_sim PROPERTIES C_VISIBILITY_PRESET hidden)
