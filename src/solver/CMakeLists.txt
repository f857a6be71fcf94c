# The CVODE wrapper: one SUNContext per integrator, CVODE linked statically.
add_library(auv_solver STATIC integrator.c integ_snapshot.c)
target_include_directories(auv_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(auv_solver PUBLIC sundials_static m)

# Exact FMU states need CVODE's private headers (integ_snapshot.c), which only SUNDIALS'
# source tree has: the dependencies built from source keep it; with the system's SUNDIALS
# (-DAUV_SYSTEM_DEPS=ON) it is the unpacked source package of the installed version
# (fmu/deps/Dependencies.cmake). Without it FMU states restart CVODE instead. The layout
# must be that of the library linked: integ_snapshot.c refuses any SUNDIALS but 6.4.1.
set(_cvode_impl "${AUV_SUNDIALS_SOURCE_DIR}/src/cvode/cvode_impl.h")
if(AUV_SUNDIALS_SOURCE_DIR AND EXISTS "${_cvode_impl}")
  target_include_directories(auv_solver SYSTEM PRIVATE
    ${AUV_SUNDIALS_SOURCE_DIR}/src/cvode ${AUV_SUNDIALS_SOURCE_DIR}/src/sundials)
  target_compile_definitions(auv_solver PRIVATE AUV_CVODE_INTERNALS=1)
  set(AUV_EXACT_STATES ON CACHE INTERNAL "")
  message(STATUS "solver: exact FMU states (CVODE's internal headers from ${AUV_SUNDIALS_SOURCE_DIR})")
else()
  set(AUV_EXACT_STATES OFF CACHE INTERNAL "")
  message(STATUS "solver: no CVODE internal headers: FMU states restart CVODE; the tests of "
    "exact states are reported as skipped")
endif()
