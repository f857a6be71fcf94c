# The physics library: pure C, no FMI, no CVODE, no XML.
file(GLOB AUV_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(auv_model STATIC ${AUV_MODEL_SOURCES})
target_include_directories(auv_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(auv_model PUBLIC m)
