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
