# ctest ssp.schema_*: an SSD (or the SystemStructure.ssd inside an .ssp) against the project's
# SSP 1.0 schema fmu/ssp/schema/ssd.xsd with xmllint; with MUTATE=ON, broken copies of the
# SSD must be refused, each with its own message. Any other XML file and schema the same
# way (fmu.md3_schema_*: the FMI 3.0 modelDescriptions), with the mutations of CASES.
#   cmake -DXMLLINT=xmllint -DSCHEMA=ssd.xsd -DFILE=x.ssd|x.ssp|x.xml -DWORK=dir
#         [-DMUTATE=ON [-DCASES=file: lines "text|replacement|message"]] -P schema_check.cmake
cmake_minimum_required(VERSION 3.25)
foreach(v XMLLINT SCHEMA FILE WORK)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "schema_check.cmake: -D${v}=... missing")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(ssd ${FILE})
if(FILE MATCHES "[.]ssp$")
  # the .ssp as shipped: a zip whose SystemStructure.ssd is what other hosts read
  execute_process(COMMAND ${CMAKE_COMMAND} -E tar xf ${FILE} WORKING_DIRECTORY ${WORK}
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR NOT EXISTS ${WORK}/SystemStructure.ssd)
    message(FATAL_ERROR "${FILE}: cannot unpack SystemStructure.ssd")
  endif()
  set(ssd ${WORK}/SystemStructure.ssd)
endif()

function(validate file result output)
  execute_process(COMMAND ${XMLLINT} --noout --nonet --schema ${SCHEMA} ${file}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(${result} ${rc} PARENT_SCOPE)
  set(${output} "${out}${err}" PARENT_SCOPE)
endfunction()

validate(${ssd} rc out)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${FILE}: not valid against ${SCHEMA}")
endif()
if(NOT MUTATE)
  return()
endif()

# text to replace (first occurrence), replacement, what xmllint must say
file(READ ${ssd} text)
set(cases
  "<ssd:Elements>|<ssd:Elementz>|Elementz"
  "kind=\"input\"|kind=\"in\"|attribute 'kind'"
  "<ssd:Connections>|<ssd:Connections><ssd:Connection startConnector=\"x\"/>|endConnector.*required"
  "endElement=\"vehicle\"|endElement=\"vehicel\"|TopConnectionEnd"
  "<ssc:Real unit=\"m\"/>|<ssc:Real unit=\"ft\"/>|ConnectorUnits"
  "name=\"delta_s\" kind=\"input\"|name=\"delta_r\" kind=\"input\"|ConnectorNames"
  "ParameterSet version=\"1.0\"|ParameterSet version=\"1.1\"|attribute 'version'"
  "<ssv:Real value=\"1.54\"/>|<ssv:Real value=\"fast\"/>|xs:double"
  "baseStepSize=\"0.05\"|baseStepSize=\"0\"|minExclusive"
  "baseStepSize=\"0.05\"|stepSize=\"0.05\"|baseStepSize' is required"
  "implementation=\"CoSimulation\"|implementation=\"cs\"|attribute 'implementation'"
  "</ssd:Units>|</ssd:Units><ssd:Units/>|Units")
if(DEFINED CASES)
  file(STRINGS ${CASES} cases REGEX "^[^#]")
endif()
set(i 0)
foreach(c IN LISTS cases)
  string(REPLACE "|" ";" c "${c}")
  list(GET c 0 from)
  list(GET c 1 to)
  list(GET c 2 expect)
  string(FIND "${text}" "${from}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "mutation ${i}: '${from}' not in ${FILE}")
  endif()
  string(SUBSTRING "${text}" 0 ${at} head)
  string(LENGTH "${from}" fl)
  math(EXPR after "${at} + ${fl}")
  string(SUBSTRING "${text}" ${after} -1 tail)
  file(WRITE ${WORK}/mutant_${i}.xml "${head}${to}${tail}")
  validate(${WORK}/mutant_${i}.xml rc out)
  if(rc EQUAL 0 OR NOT out MATCHES "${expect}")
    message(FATAL_ERROR "mutation ${i} ('${from}' -> '${to}') not refused with '${expect}' "
                        "(xmllint exit ${rc}):\n${out}")
  endif()
  message(STATUS "refused: '${from}' -> '${to}'")
  math(EXPR i "${i} + 1")
endforeach()
message(STATUS "${i} broken copies refused")
