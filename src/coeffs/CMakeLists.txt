# Coefficient-set loader: XML (validated against resources/coeffset.xsd) -> vehicle_params.
find_package(Threads REQUIRED)
file(GLOB AUV_COEFFS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(auv_coeffs STATIC ${AUV_COEFFS_SOURCES})
target_include_directories(auv_coeffs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(auv_coeffs PUBLIC auv_model auv_port auv_libxml2 Threads::Threads m)
