# Unit tests: every tests/unit/test_*.c is one executable and one ctest test.
# They link the physics, the coefficient loader and (when present) the solver.
file(GLOB AUV_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${AUV_UNIT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/testutil.c ${CMAKE_CURRENT_SOURCE_DIR}/testcheck.c)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    AUV_SOURCE_DIR="${CMAKE_SOURCE_DIR}" AUV_RESOURCES_DIR="${CMAKE_SOURCE_DIR}/resources"
    AUV_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
  target_link_libraries(${name} PRIVATE auv_model)
  foreach(lib auv_sim auv_coeffs auv_solver)
    if(TARGET ${lib})
      target_link_libraries(${name} PRIVATE ${lib})
    endif()
  endforeach()
  add_test(NAME unit.${name} COMMAND ${name})
endforeach()
