# The autopilot: control laws and guidance as a pure-C library, unit-tested alone. Its FMU
# adapter is src/autopilot_fmu.
add_library(auv_autopilot STATIC control.c guidance.c waypoints_csv.c autopilot.c manoeuvre.c)
target_include_directories(auv_autopilot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(auv_autopilot PUBLIC auv_port m)
set_target_properties(auv_autopilot PROPERTIES C_VISIBILITY_PRESET hidden)

# tests/unit/test_autopilot_*.c are built by tests/unit/CMakeLists.txt, which is processed
# after this directory: link the control laws to them once every directory has been read.
function(auv_autopilot_link_unit_tests)
  file(GLOB tests ${CMAKE_SOURCE_DIR}/tests/unit/test_autopilot_*.c)
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    if(TARGET ${name})
      target_link_libraries(${name} PRIVATE auv_autopilot)
      target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/src/autopilot)
      target_compile_definitions(${name} PRIVATE AUV_BINARY_DIR="${CMAKE_BINARY_DIR}")
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL auv_autopilot_link_unit_tests)
