# The SSP system REMUS 100 + Autopilot: target `ssp` packs SystemStructure.ssd and the two FMUs
# (as resources/REMUS100.fmu and resources/Autopilot.fmu) into build/fmu/REMUS100_autopilot.ssp
# with fmu/fmuzip (sorted entries, fixed time stamps). Added from src/autopilot/CMakeLists.txt,
# because it needs the Autopilot FMU; REMUS100.fmu comes from fmu/CMakeLists.txt.
set(SSP_NAME REMUS100_autopilot)
set(SSP_STAGE ${CMAKE_BINARY_DIR}/fmu/ssp_stage/${SSP_NAME})
set(SSP_OUT ${CMAKE_BINARY_DIR}/fmu/${SSP_NAME}.ssp)
set(SSP_SSD ${CMAKE_CURRENT_SOURCE_DIR}/SystemStructure.ssd)
set(SSP_FMUS ${CMAKE_BINARY_DIR}/fmu/REMUS100.fmu ${CMAKE_BINARY_DIR}/fmu/Autopilot.fmu)

add_custom_command(
  OUTPUT ${SSP_OUT}
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${SSP_STAGE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SSP_STAGE}/resources
  COMMAND ${CMAKE_COMMAND} -E copy ${SSP_SSD} ${SSP_STAGE}/SystemStructure.ssd
  COMMAND ${CMAKE_COMMAND} -E copy ${SSP_FMUS} ${SSP_STAGE}/resources/
  COMMAND fmuzip ${SSP_OUT} ${SSP_STAGE}
  DEPENDS fmuzip ${SSP_SSD} ${SSP_FMUS}
  COMMENT "fmuzip: ${SSP_NAME}.ssp"
  VERBATIM)
add_custom_target(ssp ALL DEPENDS ${SSP_OUT})
# the FMUs are outputs of other directories: order by target, the files then exist
add_dependencies(ssp Autopilot_fmu REMUS100_fmu)
