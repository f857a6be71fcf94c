# Runs a list of manoeuvre scenarios (the `manoeuvres` and `crosscheck` targets).
#   cmake -DRUNNER=run_manoeuvre.cmake -DSCN_DIR=... -DOUT=... -DMANOEUVRES=a,b,c
#         [-DVALIDATION_RUNS=d,e -DVALIDATION=validation.txt]
#         [-DCROSSCHECK=dir -DTOOL_VERSION=x.y.z -DCHECKER=crosscheck_check]
#         -DFMURUN=... -DFIGTOOL=... -DFMU_DIR=... -DAP_RESOURCES=... [-DGNUPLOT=...
#         -DPLOT_GP=... -DFIG_GP=...] -P manoeuvres_all.cmake
# Writes OUT/<name>.csv, .png, _figures.png, _figures.tsv per manoeuvre, OUT/figures.md,
# and with VALIDATION_RUNS OUT/validation.md (also printed).
cmake_minimum_required(VERSION 3.25)
string(REPLACE "," ";" names "${MANOEUVRES}")
string(REPLACE "," ";" vnames "${VALIDATION_RUNS}")
set(pass -DFMURUN=${FMURUN} -DFIGTOOL=${FIGTOOL} -DFMU_DIR=${FMU_DIR}
    -DAP_RESOURCES=${AP_RESOURCES} -DOUT=${OUT})
if(GNUPLOT AND NOT CROSSCHECK)
  list(APPEND pass -DGNUPLOT=${GNUPLOT} -DPLOT_GP=${PLOT_GP} -DFIG_GP=${FIG_GP})
endif()
if(CROSSCHECK)
  list(APPEND pass -DCROSSCHECK=${CROSSCHECK} -DTOOL_VERSION=${TOOL_VERSION})
endif()
file(MAKE_DIRECTORY ${OUT})
set(table_args "")
foreach(name IN LISTS names vnames)
  execute_process(COMMAND ${CMAKE_COMMAND} ${pass} -DSCENARIO=${SCN_DIR}/${name}.scn
                          -DNAME=${name} -P ${RUNNER}
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "manoeuvre ${name} failed")
  endif()
  if(CROSSCHECK AND CHECKER)
    # every tree must pass the cross-check rules before it is handed out
    file(STRINGS ${SCN_DIR}/${name}.scn ml REGEX "^model[ \t]")
    string(REGEX REPLACE "^model[ \t]+" "" ml "${ml}")
    execute_process(COMMAND ${CHECKER}
                            ${CROSSCHECK}/${name}/fmus/2.0/cs/linux64/auv_fmu/${TOOL_VERSION}/${ml}
                    RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "manoeuvre ${name}: the cross-check files break the rules")
    endif()
  endif()
  file(STRINGS ${SCN_DIR}/${name}.scn tl REGEX "^title[ \t]")
  string(REGEX REPLACE "^title[ \t]+" "" tl "${tl}")
  if(EXISTS ${OUT}/${name}_figures.tsv)
    list(APPEND table_args "${tl} (${name})=${OUT}/${name}_figures.tsv")
  endif()
endforeach()
if(NOT CROSSCHECK)
  execute_process(COMMAND ${FIGTOOL} table ${OUT}/figures.md ${table_args} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "figures table failed")
  endif()
  message(STATUS "figures: ${OUT}/figures.md; CSV and PNG per manoeuvre in ${OUT}")
endif()
if(VALIDATION AND vnames)
  execute_process(COMMAND ${FIGTOOL} validate ${VALIDATION} ${OUT} ${OUT}/validation.md
                  RESULT_VARIABLE rc)
  message(STATUS "validation table: ${OUT}/validation.md")
  if(NOT rc EQUAL 0)
    message(WARNING "validation: a figure is outside its band (see the table above)")
  endif()
endif()
