# ctest manoeuvre.crosscheck_<NAME>: the cross-check production of one manoeuvre, its
# files against the FMI cross-check rules, and a replay that uses nothing but those files.
#   cmake -DRUNNER=run_manoeuvre.cmake -DCHECKER=crosscheck_check -DSCENARIO=... -DNAME=...
#         -DOUT=dir -DTOOL_VERSION=x.y.z -DFMURUN=... -DFIGTOOL=... -DFMU_DIR=...
#         -DAP_RESOURCES=... -P crosscheck_test.cmake
# 1. run_manoeuvre.cmake with CROSSCHECK (the `crosscheck` target's step for NAME);
# 2. crosscheck_check on OUT/xc/NAME/fmus/2.0/cs/linux64/auv_fmu/TOOL_VERSION/<Model>;
# 3. fmurun on the published <Model>.fmu with the start values of README.txt, the settings
#    of <Model>_ref.opt and <Model>_in.csv: the result must equal <Model>_ref.csv;
# 4. negative controls: broken copies of the files must be refused by the checker, and a
#    replay from an input file with one changed sample must differ from the reference.
cmake_minimum_required(VERSION 3.25)
foreach(v RUNNER CHECKER SCENARIO NAME OUT TOOL_VERSION FMURUN FIGTOOL FMU_DIR AP_RESOURCES)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "crosscheck_test.cmake: -D${v}=... missing")
  endif()
endforeach()
file(REMOVE_RECURSE ${OUT})
set(xc ${OUT}/xc)
execute_process(COMMAND ${CMAKE_COMMAND} -DFMURUN=${FMURUN} -DFIGTOOL=${FIGTOOL}
                        -DFMU_DIR=${FMU_DIR} -DAP_RESOURCES=${AP_RESOURCES} -DOUT=${OUT}/runs
                        -DCROSSCHECK=${xc} -DTOOL_VERSION=${TOOL_VERSION}
                        -DSCENARIO=${SCENARIO} -DNAME=${NAME} -P ${RUNNER}
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the cross-check production of ${NAME} failed")
endif()
file(STRINGS ${SCENARIO} mline REGEX "^model[ \t]")
string(REGEX REPLACE "^model[ \t]+" "" model "${mline}")
set(dir ${xc}/${NAME}/fmus/2.0/cs/linux64/auv_fmu/${TOOL_VERSION}/${model})
if(NOT IS_DIRECTORY ${dir})
  message(FATAL_ERROR "no cross-check directory ${dir}")
endif()

# ---- 2. the layout and the rules ------------------------------------------------------
execute_process(COMMAND ${CHECKER} ${dir} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${dir} does not comply with the cross-check rules")
endif()

# ---- 3. replay from the published files only ------------------------------------------
file(STRINGS ${dir}/${model}_ref.opt optlines)
foreach(l IN LISTS optlines)
  if(l MATCHES "^([A-Za-z]+), *(.*)$")
    set(opt_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
  endif()
endforeach()
# the start values are the indented NAME=VALUE lines after "Start values" in README.txt
file(STRINGS ${dir}/README.txt readme)
set(sets "")
set(in_block OFF)
foreach(l IN LISTS readme)
  if(l MATCHES "^Start values")
    set(in_block ON)
  elseif(in_block AND l MATCHES "^    ([A-Za-z_][A-Za-z0-9_]*=[^ ]+)$")
    list(APPEND sets --set ${CMAKE_MATCH_1})
  elseif(in_block AND l MATCHES "^Files")
    set(in_block OFF)
  endif()
endforeach()
message(STATUS "replay: StopTime ${opt_StopTime}, StepSize ${opt_StepSize}, RelTol ${opt_RelTol}, ${sets}")
function(replay input result)
  execute_process(COMMAND ${FMURUN} --start ${opt_StartTime} --stop ${opt_StopTime}
                          --step ${opt_StepSize} --tolerance ${opt_RelTol} ${sets}
                          --input ${input} --output ${result} ${dir}/${model}.fmu
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "replay of ${input} failed: ${err}")
  endif()
endfunction()
replay(${dir}/${model}_in.csv ${OUT}/replay.csv)
# the same FMU fed the same doubles: equal to the last bit (see run_manoeuvre.cmake)
execute_process(COMMAND ${FIGTOOL} compare ${dir}/${model}_ref.csv ${OUT}/replay.csv 1e-9 1e-9
                RESULT_VARIABLE rc OUTPUT_VARIABLE cmp)
message("${cmp}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the replay from the cross-check files differs from ${model}_ref.csv")
endif()

# ---- 4. negative controls ---------------------------------------------------------------
# each: file to break, text to replace, its replacement, what the checker must say
set(broken ${OUT}/broken/fmus/2.0/cs/linux64/auv_fmu/${TOOL_VERSION}/${model})
set(cases
  "_ref.csv|\"x\"|x|not in double quotes"
  "_ref.csv|\"psi\"|\"heading\"|no variable of the FMU"
  "_in.csv|\"delta_r\"|\"x\"|not an input of the FMU.*no column for the FMU input delta_r"
  "_ref.opt|RelTol|Tolerance|required element RelTol missing"
  "_ref.opt|StepSize, |StepSize, 99999|StepSize [0-9.e+]+ outside")
foreach(c IN LISTS cases)
  string(REPLACE "|" ";" c "${c}")
  list(GET c 0 suffix)
  list(GET c 1 from)
  list(GET c 2 to)
  list(GET c 3 expect)
  file(REMOVE_RECURSE ${OUT}/broken)
  file(MAKE_DIRECTORY ${broken})
  file(GLOB files ${dir}/*)
  file(COPY ${files} DESTINATION ${broken})
  file(READ ${broken}/${model}${suffix} text)
  string(FIND "${text}" "${from}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "negative control: '${from}' not in ${model}${suffix}")
  endif()
  string(SUBSTRING "${text}" 0 ${at} head)
  string(LENGTH "${from}" fl)
  math(EXPR after "${at} + ${fl}")
  string(SUBSTRING "${text}" ${after} -1 tail)
  file(WRITE ${broken}/${model}${suffix} "${head}${to}${tail}")
  execute_process(COMMAND ${CHECKER} ${broken} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 1 OR NOT out MATCHES "${expect}")
    message(FATAL_ERROR "negative control (${model}${suffix}: '${from}' -> '${to}') not "
                        "refused with '${expect}' (exit ${rc}):\n${out}")
  endif()
  message(STATUS "refused as expected: ${model}${suffix} '${from}' -> '${to}'")
endforeach()
# a stray file, and a time column that goes back
file(REMOVE_RECURSE ${OUT}/broken)
file(MAKE_DIRECTORY ${broken})
file(GLOB files ${dir}/*)
file(COPY ${files} DESTINATION ${broken})
file(WRITE ${broken}/notCompliantWithLatestRules "")
execute_process(COMMAND ${CHECKER} ${broken} RESULT_VARIABLE rc OUTPUT_VARIABLE out)
if(NOT rc EQUAL 1 OR NOT out MATCHES "unexpected file notCompliantWithLatestRules")
  message(FATAL_ERROR "negative control (stray file) not refused:\n${out}")
endif()

# one input sample (the first input column) changed in the middle of the run: the replay
# must notice
file(STRINGS ${dir}/${model}_in.csv inlines)
list(LENGTH inlines nl)
math(EXPR mid "${nl} / 2")
list(GET inlines ${mid} row)
string(REPLACE "," ";" fields "${row}")
list(GET fields 0 t)
list(GET fields 1 v)
set(nv 0.1)
if(v STREQUAL "0.1")
  set(nv 0.2)
endif()
list(REMOVE_AT fields 1)
list(INSERT fields 1 ${nv})
list(JOIN fields "," changed)
list(REMOVE_AT inlines ${mid})
list(INSERT inlines ${mid} "${changed}")
list(JOIN inlines "\n" intext)
file(WRITE ${OUT}/in_changed.csv "${intext}\n")
replay(${OUT}/in_changed.csv ${OUT}/replay_changed.csv)
execute_process(COMMAND ${FIGTOOL} compare ${dir}/${model}_ref.csv ${OUT}/replay_changed.csv
                        1e-9 1e-9 RESULT_VARIABLE rc OUTPUT_VARIABLE cmp)
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "a replay from a changed input sample (t = ${t}) was not told from the "
                      "reference (exit ${rc}):\n${cmp}")
endif()
message(STATUS "a changed input sample at t = ${t} s is found by the comparison")
message(STATUS "manoeuvre.crosscheck_${NAME}: the cross-check files of ${NAME} comply and replay exactly")
