# One self-contained FMU per shipped coefficient set: build/fmu/<NAME>.fmu and the unpacked
# tree build/fmu/<NAME>/ (modelDescription.xml, binaries/linux64/<NAME>.so, resources/,
# documentation/). The shared objects are linked from the same objects (auv_fmi_obj) and
# differ only in <NAME>_identity.c, which mdgen writes together with modelDescription.xml.

# The one zip writer (packaging here, hostile archives in tests/harness) and fmuzip.
add_library(auv_zipwrite STATIC zipwrite.c)
target_include_directories(auv_zipwrite PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(auv_zipwrite PUBLIC PkgConfig::MINIZIP ZLIB::ZLIB)
add_executable(fmuzip fmuzip.c)
target_link_libraries(fmuzip PRIVATE auv_zipwrite)

if(NOT TARGET auv_fmi_obj)
  message(STATUS "fmu/: vehicle FMU objects not available; no FMUs")
  return()
endif()

set(AUV_FMU_ROOT ${CMAKE_BINARY_DIR}/fmu CACHE INTERNAL "unpacked FMU trees and .fmu files")
set(AUV_FMU_MAP ${CMAKE_CURRENT_SOURCE_DIR}/fmi.map)
set(AUV_FMU_DOC ${CMAKE_CURRENT_SOURCE_DIR}/documentation/index.html)
set(AUV_FMU_TEMPLATE ${CMAKE_SOURCE_DIR}/modelDescription.xml.in)
set(AUV_FMU_TEMPLATE3 ${CMAKE_SOURCE_DIR}/modelDescription3.xml.in)


# Everything whose change must change the GUID (sorted by the glob).
file(GLOB_RECURSE AUV_FMU_HASHED CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/src/model/*.c ${CMAKE_SOURCE_DIR}/src/model/*.h
  ${CMAKE_SOURCE_DIR}/src/coeffs/*.c ${CMAKE_SOURCE_DIR}/src/coeffs/*.h
  ${CMAKE_SOURCE_DIR}/src/solver/*.c ${CMAKE_SOURCE_DIR}/src/solver/*.h
  ${CMAKE_SOURCE_DIR}/src/port/*.c ${CMAKE_SOURCE_DIR}/src/port/*.h
  ${CMAKE_SOURCE_DIR}/src/sim/*.c ${CMAKE_SOURCE_DIR}/src/sim/*.h
  ${CMAKE_SOURCE_DIR}/src/fmi/*.c ${CMAKE_SOURCE_DIR}/src/fmi/*.h
  ${CMAKE_SOURCE_DIR}/src/vehicle_fmu/*.c ${CMAKE_SOURCE_DIR}/src/vehicle_fmu/*.h
  ${CMAKE_SOURCE_DIR}/src/vehicle_fmu/*.def
  ${CMAKE_SOURCE_DIR}/fmu/deps/*.c ${CMAKE_SOURCE_DIR}/fmu/deps/*.h ${CMAKE_SOURCE_DIR}/fmu/deps/*.cmake)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
# ... and the machine code that goes in with them: compiler, flags and the dependency builds.
set(AUV_FMU_FLAGS "${CMAKE_C_COMPILER_ID} ${CMAKE_C_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} ${CMAKE_C_FLAGS} ${CMAKE_C_FLAGS_${_bt}} sanitize=${AUV_SANITIZE} glibc-pin=${AUV_GLIBC_PINNED} deps: ${AUV_DEPS_IDENTITY} ${AUV_WIN64_IDENTITY}")
# documentation/dependencies.txt of every FMU: what is built into its binaries.
set(AUV_FMU_DEPS_DOC ${CMAKE_CURRENT_BINARY_DIR}/dependencies.txt)
file(CONFIGURE OUTPUT ${AUV_FMU_DEPS_DOC} CONTENT "Built into the binaries of this FMU (auv_fmu ${PROJECT_VERSION}):
@AUV_DEPS_IDENTITY@
Compiler: ${CMAKE_C_COMPILER_ID} ${CMAKE_C_COMPILER_VERSION}; linux64 glibc symbols pinned to GLIBC_2.28: ${AUV_GLIBC_PINNED}.
${AUV_WIN64_IDENTITY}
Their licences are in licenses/.
" @ONLY)

add_custom_target(fmus ALL)

# add_vehicle_fmu(NAME <modelIdentifier> COEFFSET <file in resources/>)
function(add_vehicle_fmu)
  cmake_parse_arguments(F "" "NAME;COEFFSET" "" ${ARGN})
  if(NOT F_NAME OR NOT F_COEFFSET)
    message(FATAL_ERROR "add_vehicle_fmu(NAME <id> COEFFSET <file>)")
  endif()
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/gen/${F_NAME})
  set(tree ${AUV_FMU_ROOT}/${F_NAME})
  set(set_file ${CMAKE_SOURCE_DIR}/resources/${F_COEFFSET})
  set(xsd ${CMAKE_SOURCE_DIR}/resources/coeffset.xsd)
  set(hash_list ${gen}/hash_inputs.txt)
  set(tree3 ${AUV_FMU_ROOT}/${F_NAME}-fmi3)
  set(hashed ${AUV_FMU_HASHED} ${set_file} ${xsd} ${AUV_FMU_TEMPLATE} ${AUV_FMU_TEMPLATE3}
      ${AUV_FMU_MAP})
  string(REPLACE ";" "\n" hash_content "${hashed}")
  file(CONFIGURE OUTPUT ${hash_list} CONTENT "${hash_content}\n")

  add_custom_command(
    OUTPUT ${tree}/modelDescription.xml ${tree3}/modelDescription.xml
           ${gen}/${F_NAME}_identity.c
    COMMAND ${CMAKE_COMMAND} -E make_directory ${tree} ${tree3}
    COMMAND mdgen --template ${AUV_FMU_TEMPLATE} --coeffset ${set_file} --xsd ${xsd}
            --id ${F_NAME} --hash-list ${hash_list} --flags "${AUV_FMU_FLAGS}"
            --version ${PROJECT_VERSION}
            --out-xml ${tree}/modelDescription.xml --out-identity ${gen}/${F_NAME}_identity.c
            --template3 ${AUV_FMU_TEMPLATE3} --out-xml3 ${tree3}/modelDescription.xml
    DEPENDS mdgen ${hashed} ${hash_list}
    COMMENT "mdgen: ${F_NAME} modelDescription.xml and GUID"
    VERBATIM)

  add_library(${F_NAME} SHARED $<TARGET_OBJECTS:auv_fmi_obj> ${gen}/${F_NAME}_identity.c
              ${AUV_DEPS_FMU_SOURCES})
  target_include_directories(${F_NAME} PRIVATE ${CMAKE_SOURCE_DIR}/src/vehicle_fmu)
  target_link_libraries(${F_NAME} PRIVATE auv_fmi_common auv_sim auv_solver auv_coeffs auv_model
                        sundials_static auv_libxml2 m)
  set_target_properties(${F_NAME} PROPERTIES PREFIX "" OUTPUT_NAME ${F_NAME}
    C_VISIBILITY_PRESET hidden LINK_DEPENDS ${AUV_FMU_MAP}
    LIBRARY_OUTPUT_DIRECTORY ${tree}/binaries/linux64)
  target_link_options(${F_NAME} PRIVATE -Wl,--version-script=${AUV_FMU_MAP} -Wl,-z,defs
                      -Wl,--exclude-libs,ALL)
  auv_portable_fmu(${F_NAME})

  auv_win64_pack_deps(${F_NAME} _win64)
  set(_lic_cmds COMMAND ${CMAKE_COMMAND} -E make_directory ${tree}/documentation/licenses)
  foreach(lic ${AUV_DEPS_LICENSES})
    # .../src/<package>/<file> -> licenses/<package>-<file>.txt
    get_filename_component(_ld ${lic} DIRECTORY)
    get_filename_component(_pkg ${_ld} NAME)
    get_filename_component(_ln ${lic} NAME)
    list(APPEND _lic_cmds COMMAND ${CMAKE_COMMAND} -E copy_if_different ${lic}
         ${tree}/documentation/licenses/${_pkg}-${_ln}.txt)
  endforeach()
  add_custom_command(
    OUTPUT ${AUV_FMU_ROOT}/${F_NAME}.fmu
    COMMAND ${CMAKE_COMMAND} -E make_directory ${tree}/resources ${tree}/documentation
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${set_file} ${xsd} ${tree}/resources/
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${AUV_FMU_DOC} ${tree}/documentation/index.html
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${AUV_FMU_DEPS_DOC} ${tree}/documentation/
    ${_lic_cmds}
    COMMAND fmuzip ${AUV_FMU_ROOT}/${F_NAME}.fmu ${tree}
    DEPENDS fmuzip ${F_NAME} $<TARGET_FILE:${F_NAME}> ${tree}/modelDescription.xml ${set_file}
            ${xsd} ${AUV_FMU_DOC} ${AUV_FMU_DEPS_DOC} ${_win64}
    COMMENT "fmuzip: ${F_NAME}.fmu"
    VERBATIM)
  add_custom_target(${F_NAME}_fmu ALL DEPENDS ${AUV_FMU_ROOT}/${F_NAME}.fmu)
  add_dependencies(fmus ${F_NAME}_fmu)

  # <NAME>-fmi3.fmu: the 3.0 description beside the same binaries, resources, documentation
  add_custom_command(
    OUTPUT ${AUV_FMU_ROOT}/${F_NAME}-fmi3.fmu
    COMMAND ${CMAKE_COMMAND} -DTREE2=${tree} -DTREE3=${tree3}
            "-DPLATFORMS=${AUV_FMI3_PLATFORMS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/fmi3_tree.cmake
    COMMAND fmuzip ${AUV_FMU_ROOT}/${F_NAME}-fmi3.fmu ${tree3}
    DEPENDS fmuzip ${AUV_FMU_ROOT}/${F_NAME}.fmu ${tree3}/modelDescription.xml
            ${CMAKE_CURRENT_SOURCE_DIR}/fmi3_tree.cmake
    COMMENT "fmuzip: ${F_NAME}-fmi3.fmu"
    VERBATIM)
  add_custom_target(${F_NAME}_fmu3 ALL DEPENDS ${AUV_FMU_ROOT}/${F_NAME}-fmi3.fmu)
  # after the 2.0 FMU's target, so that its rules (mdgen, fmuzip) never run twice at once
  add_dependencies(${F_NAME}_fmu3 ${F_NAME}_fmu)
  add_dependencies(fmus ${F_NAME}_fmu3)
endfunction()

foreach(pair "REMUS100;remus100.xml" "NPSAUV2;npsauv2.xml")
  list(GET pair 0 _id)
  list(GET pair 1 _set)
  if(EXISTS ${CMAKE_SOURCE_DIR}/resources/${_set})
    add_vehicle_fmu(NAME ${_id} COEFFSET ${_set})
  else()
    message(STATUS "fmu/: resources/${_set} missing; ${_id}.fmu not built")
  endif()
endforeach()
