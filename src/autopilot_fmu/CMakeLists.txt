# The Autopilot FMU adapter: FMI 2.0 co-simulation over the control laws (src/autopilot) and
# the framework (src/fmi), packaged with fmu/fmuzip:
#   build/fmu/Autopilot/   unpacked tree (modelDescription.xml, binaries/linux64/Autopilot.so,
#                          resources/)
#   build/fmu/Autopilot.fmu
# The SSP system (fmu/ssp) is added from here as well, since it needs this FMU.
# The unit tests of the FMU (tests/unit/test_autopilot_*.c, processed later) link its objects
# and libxml2/minizip (they read the generated modelDescription and the .ssp).
function(auv_autopilot_fmu_link_unit_tests)
  file(GLOB tests ${CMAKE_SOURCE_DIR}/tests/unit/test_autopilot_*.c)
  foreach(src ${tests})
    get_filename_component(name ${src} NAME_WE)
    if(TARGET ${name})
      target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}
                                 ${CMAKE_SOURCE_DIR}/src/fmi)
    endif()
  endforeach()
  if(TARGET test_autopilot_fmu AND TARGET auv_ap_fmu_obj)
    target_link_libraries(test_autopilot_fmu PRIVATE auv_ap_fmu_obj Autopilot_identity
                          auv_fmi_common auv_libxml2)
    add_dependencies(test_autopilot_fmu Autopilot_fmu)
  endif()
  if(TARGET test_autopilot_host AND TARGET fmurun_lib)
    target_link_libraries(test_autopilot_host PRIVATE fmurun_lib)
    add_dependencies(test_autopilot_host Autopilot_fmu)
  endif()
  if(TARGET test_autopilot_ssp)
    target_link_libraries(test_autopilot_ssp PRIVATE auv_libxml2 PkgConfig::MINIZIP)
    if(TARGET ssp)
      add_dependencies(test_autopilot_ssp ssp)
    endif()
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL auv_autopilot_fmu_link_unit_tests)

if(NOT TARGET auv_fmi_common OR NOT TARGET auv_fmi_mdgen)
  message(STATUS "src/autopilot_fmu: the FMI framework (src/fmi) not available; Autopilot.fmu skipped")
  return()
endif()

# ---- the FMU -------------------------------------------------------------------------
set(AP_TREE ${CMAKE_BINARY_DIR}/fmu/Autopilot)
set(AP_GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(AP_TEMPLATE ${CMAKE_CURRENT_SOURCE_DIR}/modelDescription.xml.in)
set(AP_MAP ${CMAKE_SOURCE_DIR}/fmu/fmi.map)
set(AP_TREE3 ${CMAKE_BINARY_DIR}/fmu/Autopilot-fmi3)
set(AP_TEMPLATE3 ${CMAKE_CURRENT_SOURCE_DIR}/modelDescription3.xml.in)
file(GLOB AP_RESOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/resources/*.csv)

# the FMU's objects without the generated identity (shared by the .so and the FMU test)
add_library(auv_ap_fmu_obj OBJECT ap_fmu_vars.c ap_fmu.c ap_cosim.c ap_fmu_state.c)
target_include_directories(auv_ap_fmu_obj PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(auv_ap_fmu_obj PUBLIC auv_autopilot auv_fmi_common PRIVATE auv_fmi2_functions
                      auv_fmi3_functions)
set_target_properties(auv_ap_fmu_obj PROPERTIES C_VISIBILITY_PRESET hidden)

add_executable(ap_mdgen ap_mdgen.c ap_fmu_vars.c)
target_link_libraries(ap_mdgen PRIVATE auv_autopilot auv_fmi_mdgen)
if(AUV_WIN64_SUBBUILD)
  return() # fmu/win64 links the DLL with the identity file the native build generated
endif()

# GUID inputs: everything whose change changes the binary or the description
file(GLOB AP_HASHED CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c
  ${CMAKE_CURRENT_SOURCE_DIR}/*.h ${CMAKE_CURRENT_SOURCE_DIR}/*.def
  ${CMAKE_SOURCE_DIR}/src/autopilot/*.c ${CMAKE_SOURCE_DIR}/src/autopilot/*.h
  ${CMAKE_SOURCE_DIR}/src/fmi/fmi_common.c ${CMAKE_SOURCE_DIR}/src/fmi/fmi_common.h
  ${CMAKE_SOURCE_DIR}/src/fmi/fmi_states.c ${CMAKE_SOURCE_DIR}/src/fmi/fmi_states.h
  ${CMAKE_SOURCE_DIR}/src/fmi/fmi_mdgen.c ${CMAKE_SOURCE_DIR}/src/fmi/fmi_mdgen.h
  ${CMAKE_SOURCE_DIR}/src/fmi/fmi2_api.h ${CMAKE_SOURCE_DIR}/src/fmi/fmi_model.h
  ${CMAKE_SOURCE_DIR}/src/fmi/fmi2_functions.c ${CMAKE_SOURCE_DIR}/src/fmi/fmi3_functions.c
  ${CMAKE_SOURCE_DIR}/src/fmi/fmi3_api.h ${CMAKE_SOURCE_DIR}/src/port/port.c
  ${CMAKE_SOURCE_DIR}/src/port/port.h)
list(APPEND AP_HASHED ${AP_TEMPLATE} ${AP_TEMPLATE3} ${AP_MAP})
string(REPLACE ";" "\n" _ap_hash_content "${AP_HASHED}")
file(CONFIGURE OUTPUT ${AP_GEN}/hash_inputs.txt CONTENT "${_ap_hash_content}\n")
string(TOUPPER "${CMAKE_BUILD_TYPE}" _ap_bt)
set(AP_FLAGS "${CMAKE_C_COMPILER_ID} ${CMAKE_C_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} ${CMAKE_C_FLAGS} ${CMAKE_C_FLAGS_${_ap_bt}} sanitize=${AUV_SANITIZE} glibc-pin=${AUV_GLIBC_PINNED} ${AUV_WIN64_IDENTITY}")

add_custom_command(
  OUTPUT ${AP_TREE}/modelDescription.xml ${AP_TREE3}/modelDescription.xml
         ${AP_GEN}/Autopilot_identity.c
  COMMAND ${CMAKE_COMMAND} -E make_directory ${AP_TREE} ${AP_TREE3}
  COMMAND ap_mdgen --template ${AP_TEMPLATE} --hash-list ${AP_GEN}/hash_inputs.txt
          --flags "${AP_FLAGS}" --version ${PROJECT_VERSION}
          --out-xml ${AP_TREE}/modelDescription.xml --out-identity ${AP_GEN}/Autopilot_identity.c
          --template3 ${AP_TEMPLATE3} --out-xml3 ${AP_TREE3}/modelDescription.xml
  DEPENDS ap_mdgen ${AP_HASHED} ${AP_GEN}/hash_inputs.txt
  COMMENT "ap_mdgen: Autopilot modelDescription.xml and GUID"
  VERBATIM)

add_library(Autopilot_identity STATIC ${AP_GEN}/Autopilot_identity.c)
target_include_directories(Autopilot_identity PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CMAKE_SOURCE_DIR}/src/autopilot
                           ${CMAKE_SOURCE_DIR}/src/fmi)
set_target_properties(Autopilot_identity PROPERTIES C_VISIBILITY_PRESET hidden)

add_library(Autopilot SHARED $<TARGET_OBJECTS:auv_ap_fmu_obj>)
target_link_libraries(Autopilot PRIVATE Autopilot_identity auv_autopilot auv_fmi_common m)
set_target_properties(Autopilot PROPERTIES PREFIX "" OUTPUT_NAME Autopilot
  C_VISIBILITY_PRESET hidden LINK_DEPENDS ${AP_MAP}
  LIBRARY_OUTPUT_DIRECTORY ${AP_TREE}/binaries/linux64)
target_link_options(Autopilot PRIVATE -Wl,--version-script=${AP_MAP} -Wl,-z,defs
                    -Wl,--exclude-libs,ALL)
auv_portable_fmu(Autopilot)

set(AP_FMU ${CMAKE_BINARY_DIR}/fmu/Autopilot.fmu)
set(AP_RES_COPIES "")
foreach(r ${AP_RESOURCES})
  get_filename_component(_rn ${r} NAME)
  list(APPEND AP_RES_COPIES ${AP_TREE}/resources/${_rn})
endforeach()
auv_win64_pack_deps(Autopilot _ap_win64)
add_custom_command(
  OUTPUT ${AP_FMU}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${AP_TREE}/resources
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${AP_RESOURCES} ${AP_TREE}/resources/
  COMMAND fmuzip ${AP_FMU} ${AP_TREE}
  DEPENDS fmuzip Autopilot $<TARGET_FILE:Autopilot> ${AP_TREE}/modelDescription.xml
          ${AP_RESOURCES} ${_ap_win64}
  COMMENT "fmuzip: Autopilot.fmu"
  VERBATIM)
add_custom_target(Autopilot_fmu ALL DEPENDS ${AP_FMU})
# The FMI 3.0 FMU: the same binaries under FMI 3.0's platform names (auv_fmi3_tree).
set(AP_FMU3 ${CMAKE_BINARY_DIR}/fmu/Autopilot-fmi3.fmu)
add_custom_command(
  OUTPUT ${AP_FMU3}
  COMMAND ${CMAKE_COMMAND} -DTREE2=${AP_TREE} -DTREE3=${AP_TREE3}
          "-DPLATFORMS=${AUV_FMI3_PLATFORMS}" -P ${CMAKE_SOURCE_DIR}/fmu/fmi3_tree.cmake
  COMMAND fmuzip ${AP_FMU3} ${AP_TREE3}
  DEPENDS fmuzip ${AP_FMU} ${AP_TREE3}/modelDescription.xml ${CMAKE_SOURCE_DIR}/fmu/fmi3_tree.cmake
  COMMENT "fmuzip: Autopilot-fmi3.fmu"
  VERBATIM)
add_custom_target(Autopilot_fmu3 ALL DEPENDS ${AP_FMU3})
# after the 2.0 FMU's target, so that its rules (ap_mdgen, fmuzip) never run twice at once
add_dependencies(Autopilot_fmu3 Autopilot_fmu)

# fmuzip is defined by fmu/CMakeLists.txt, read after this directory; say so if it is not.
function(auv_autopilot_check_fmuzip)
  if(NOT TARGET fmuzip)
    message(WARNING "src/autopilot_fmu: fmu/ defines no fmuzip target; Autopilot.fmu and the "
                    ".ssp cannot be packed")
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL auv_autopilot_check_fmuzip)

# ---- the SSP system (plant + autopilot) -----------------------------------------------
if(EXISTS ${CMAKE_SOURCE_DIR}/fmu/ssp/CMakeLists.txt)
  add_subdirectory(${CMAKE_SOURCE_DIR}/fmu/ssp ${CMAKE_BINARY_DIR}/fmu_ssp)
endif()
