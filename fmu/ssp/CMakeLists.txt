# The SSP systems vehicle + Autopilot: target `ssp` packs each system structure (as
# SystemStructure.ssd) and its two FMUs (as resources/<vehicle>.fmu and
# resources/Autopilot.fmu) with fmu/fmuzip (sorted entries, fixed time stamps):
#   build/fmu/REMUS100_autopilot.ssp   from SystemStructure.ssd
#   build/fmu/NPSAUV2_autopilot.ssp    from NPSAUV2_autopilot.ssd
# Added from src/autopilot/CMakeLists.txt, because it needs the Autopilot FMU; the vehicle
# FMUs come from fmu/CMakeLists.txt.

# auv_add_ssp(NAME SSD VEHICLE): build/fmu/NAME.ssp from SSD with VEHICLE.fmu and the autopilot.
function(auv_add_ssp name ssd vehicle)
  set(stage ${CMAKE_BINARY_DIR}/fmu/ssp_stage/${name})
  set(out ${CMAKE_BINARY_DIR}/fmu/${name}.ssp)
  set(fmus ${CMAKE_BINARY_DIR}/fmu/${vehicle}.fmu ${CMAKE_BINARY_DIR}/fmu/Autopilot.fmu)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${stage}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${stage}/resources
    COMMAND ${CMAKE_COMMAND} -E copy ${ssd} ${stage}/SystemStructure.ssd
    COMMAND ${CMAKE_COMMAND} -E copy ${fmus} ${stage}/resources/
    COMMAND fmuzip ${out} ${stage}
    DEPENDS fmuzip ${ssd} ${fmus}
    COMMENT "fmuzip: ${name}.ssp"
    VERBATIM)
endfunction()

auv_add_ssp(REMUS100_autopilot ${CMAKE_CURRENT_SOURCE_DIR}/SystemStructure.ssd REMUS100)
set(_ssp_outputs ${CMAKE_BINARY_DIR}/fmu/REMUS100_autopilot.ssp)
set(_ssp_vehicles REMUS100_fmu)
# fmu/CMakeLists.txt builds NPSAUV2.fmu whenever its coefficient set exists
if(EXISTS ${CMAKE_SOURCE_DIR}/resources/npsauv2.xml)
  auv_add_ssp(NPSAUV2_autopilot ${CMAKE_CURRENT_SOURCE_DIR}/NPSAUV2_autopilot.ssd NPSAUV2)
  list(APPEND _ssp_outputs ${CMAKE_BINARY_DIR}/fmu/NPSAUV2_autopilot.ssp)
  list(APPEND _ssp_vehicles NPSAUV2_fmu)
endif()
add_custom_target(ssp ALL DEPENDS ${_ssp_outputs})
# the FMUs are outputs of other directories: order by target, the files then exist
add_dependencies(ssp Autopilot_fmu ${_ssp_vehicles})

# The SSD files and the .ssp as built against the SSP 1.0 structure (fmu/ssp/schema/ssd.xsd,
# the project's reading of the standard plus the OSP annotations) with xmllint; the
# SystemStructure.ssd of every .ssp as shipped; broken copies must be refused.
find_program(AUV_XMLLINT xmllint)
if(AUV_XMLLINT)
  set(_ssp_schema ${CMAKE_CURRENT_SOURCE_DIR}/schema/ssd.xsd)
  set(_ssp_check ${CMAKE_CURRENT_SOURCE_DIR}/schema_check.cmake)
  set(_ssp_work ${CMAKE_CURRENT_BINARY_DIR}/schema_check)
  add_test(NAME ssp.schema_remus_ssd
    COMMAND ${CMAKE_COMMAND} -DXMLLINT=${AUV_XMLLINT} -DSCHEMA=${_ssp_schema}
            -DFILE=${CMAKE_CURRENT_SOURCE_DIR}/SystemStructure.ssd -DWORK=${_ssp_work}/remus_ssd
            -DMUTATE=ON -P ${_ssp_check})
  foreach(_out ${_ssp_outputs})
    get_filename_component(_n ${_out} NAME_WE)
    add_test(NAME ssp.schema_${_n}
      COMMAND ${CMAKE_COMMAND} -DXMLLINT=${AUV_XMLLINT} -DSCHEMA=${_ssp_schema} -DFILE=${_out}
              -DWORK=${_ssp_work}/${_n} -P ${_ssp_check})
  endforeach()
else()
  message(WARNING "xmllint (libxml2-utils) not found: the ssp.schema_* tests are not defined")
endif()
