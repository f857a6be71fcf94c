# The surface-wave manoeuvres (the `manoeuvre_waves` target): runs scenarios/remus_waves_*.scn
# through run_manoeuvre.cmake, compares them (waves_compare sea / decay) and plots depth and
# pitch of the sea-state-3 run and the calm run on the same axes.
#   cmake -DRUNNER=run_manoeuvre.cmake -DSCN_DIR=... -DOUT=... -DWAVES_TOOL=waves_compare
#         -DWAVES_GP=waves_plot.gp -DFMURUN=... -DFIGTOOL=... -DFMU_DIR=... -DAP_RESOURCES=...
#         [-DGNUPLOT=... -DPLOT_GP=... -DFIG_GP=...] -P waves_all.cmake
# Writes OUT/remus_waves_*.csv (and .png), OUT/remus_waves_sea.tsv, OUT/remus_waves_decay.tsv
# and OUT/remus_waves.png.
cmake_minimum_required(VERSION 3.25)
set(names remus_waves_calm remus_waves_ss3 remus_waves_regular_2m remus_waves_regular_6m)
set(pass -DFMURUN=${FMURUN} -DFIGTOOL=${FIGTOOL} -DFMU_DIR=${FMU_DIR}
    -DAP_RESOURCES=${AP_RESOURCES} -DOUT=${OUT})
if(GNUPLOT)
  list(APPEND pass -DGNUPLOT=${GNUPLOT} -DPLOT_GP=${PLOT_GP} -DFIG_GP=${FIG_GP})
endif()
file(MAKE_DIRECTORY ${OUT})
foreach(name IN LISTS names)
  execute_process(COMMAND ${CMAKE_COMMAND} ${pass} -DSCENARIO=${SCN_DIR}/${name}.scn
                          -DNAME=${name} -P ${RUNNER}
                  RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "manoeuvre ${name} failed")
  endif()
endforeach()
# a failed physics check is reported (the ctest manoeuvre.waves_* fail on it); a tool error stops
foreach(cmp "sea;${OUT}/remus_waves_calm.csv;${SCN_DIR}/remus_waves_ss3.scn;${OUT}/remus_waves_ss3.csv"
            "decay;${SCN_DIR}/remus_waves_regular_2m.scn;${OUT}/remus_waves_regular_2m.csv;${OUT}/remus_waves_regular_6m.csv")
  list(GET cmp 0 kind)
  execute_process(COMMAND ${WAVES_TOOL} ${cmp} --out ${OUT}/remus_waves_${kind}.tsv
                  RESULT_VARIABLE rc)
  if(rc EQUAL 1)
    message(WARNING "waves_compare ${kind}: a check failed (see above)")
  elseif(NOT rc EQUAL 0)
    message(FATAL_ERROR "waves_compare ${kind} failed (${rc})")
  endif()
endforeach()
if(GNUPLOT)
  foreach(name remus_waves_calm remus_waves_ss3)
    if(NOT EXISTS ${OUT}/${name}.plain.csv)
      execute_process(COMMAND ${FIGTOOL} plain ${OUT}/${name}.csv ${OUT}/${name}.plain.csv
                      RESULT_VARIABLE rc)
      if(NOT rc EQUAL 0)
        message(FATAL_ERROR "${name}: plain CSV failed")
      endif()
    endif()
  endforeach()
  file(STRINGS ${SCN_DIR}/remus_waves_ss3.scn tl REGEX "^title[ \t]")
  string(REGEX REPLACE "^title[ \t]+" "" tl "${tl}")
  execute_process(COMMAND ${GNUPLOT} -e
    "calm='${OUT}/remus_waves_calm.plain.csv'; waves='${OUT}/remus_waves_ss3.plain.csv'; png='${OUT}/remus_waves.png'; ttl='${tl}, vs calm water'"
    ${WAVES_GP} RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "waves_plot.gp failed: ${err}")
  endif()
  message(STATUS "waves: depth and pitch, waves vs calm: ${OUT}/remus_waves.png")
else()
  message(STATUS "waves: gnuplot not found, no plot; runs in ${OUT}")
endif()
message(STATUS "waves: figures in ${OUT}/remus_waves_sea.tsv and ${OUT}/remus_waves_decay.tsv")
