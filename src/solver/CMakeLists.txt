# The CVODE wrapper: one SUNContext per integrator, CVODE linked statically.
add_library(auv_solver STATIC integrator.c)
target_include_directories(auv_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(auv_solver PUBLIC sundials_static m)
