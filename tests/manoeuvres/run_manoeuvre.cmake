# Runs one manoeuvre scenario (tests/manoeuvres/scenarios/NAME.scn) and computes its figures.
#   cmake -DSCENARIO=... -DNAME=... -DOUT=dir -DFMURUN=... -DFIGTOOL=... -DFMU_DIR=build/fmu
#         -DAP_RESOURCES=src/autopilot/resources [-DCHECK=ON] [-DGNUPLOT=... -DPLOT_GP=...
#         -DFIG_GP=...] [-DCROSSCHECK=build/crosscheck] -P run_manoeuvre.cmake
#
# Scenario lines (# starts a comment):
#   title TEXT               what the manoeuvre is (table heading, plots)
#   model ID                 vehicle FMU (FMU_DIR/ID.fmu), also the cross-check model name
#   system FILE              system (FMU_DIR/FILE, .ssp or .ssd): run with fmurun --system;
#                            without it the vehicle FMU runs alone
#   trim SPEED               start in the steady run at SPEED: the vehicle's trim is computed
#                            first (fmurun on the FMU alone) and handed to the autopilot
#                            (delta_r_trim, delta_s_trim, theta_trim, n_nominal = trim_n,
#                            u_nominal = speed_cmd = SPEED)
#   vehicle NAME=VALUE       a vehicle parameter, in the trim run and the manoeuvre run
#   set COMPONENT.NAME=VALUE a --set of the system run (after the trim values: overrides)
#   run ARGS...              further fmurun arguments (--stop, --step, --master, --tolerance)
#   figures KIND ARGS...     manoeuvre_figures KIND RUN.csv ARGS (@RESOURCES@ = AP_RESOURCES)
#   check SPEC               with CHECK=ON: manoeuvre_figures --check SPEC
# Outputs in OUT: NAME.csv (the run), NAME.plain.csv (single-FMU names), NAME_figures.tsv,
# NAME_figures.gp, NAME.png (plot_run.gp) and NAME_figures.png (manoeuvre_plot.gp) when
# gnuplot is given; with CROSSCHECK the FMI cross-check files of the vehicle FMU.
cmake_minimum_required(VERSION 3.25)
foreach(v SCENARIO NAME OUT FMURUN FIGTOOL FMU_DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "run_manoeuvre.cmake: -D${v}=... missing")
  endif()
endforeach()
file(STRINGS ${SCENARIO} lines)
set(title ${NAME})
set(model "")
set(system "")
set(trim "")
set(vehicle_sets "")
set(sys_sets "")
set(run_args "")
set(fig_kind "")
set(fig_args "")
set(checks "")
foreach(line IN LISTS lines)
  string(STRIP "${line}" line)
  if(line STREQUAL "" OR line MATCHES "^#")
    continue()
  endif()
  if(NOT line MATCHES "^([a-z]+)[ \t]+(.*)$")
    message(FATAL_ERROR "${SCENARIO}: cannot read line '${line}'")
  endif()
  set(key ${CMAKE_MATCH_1})
  set(rest "${CMAKE_MATCH_2}")
  separate_arguments(words UNIX_COMMAND "${rest}")
  if(key STREQUAL "title")
    set(title "${rest}")
  elseif(key STREQUAL "model")
    set(model ${rest})
  elseif(key STREQUAL "system")
    set(system ${rest})
  elseif(key STREQUAL "trim")
    set(trim ${rest})
  elseif(key STREQUAL "vehicle")
    list(APPEND vehicle_sets ${rest})
  elseif(key STREQUAL "set")
    list(APPEND sys_sets --set ${rest})
  elseif(key STREQUAL "run")
    list(APPEND run_args ${words})
  elseif(key STREQUAL "figures")
    list(POP_FRONT words fig_kind)
    string(REPLACE "@RESOURCES@" "${AP_RESOURCES}" words "${words}")
    set(fig_args ${words})
  elseif(key STREQUAL "check")
    list(APPEND checks --check ${rest})
  else()
    message(FATAL_ERROR "${SCENARIO}: unknown key '${key}'")
  endif()
endforeach()
if(model STREQUAL "")
  message(FATAL_ERROR "${SCENARIO}: no 'model' line")
endif()
set(fmu ${FMU_DIR}/${model}.fmu)
file(MAKE_DIRECTORY ${OUT})
set(csv ${OUT}/${NAME}.csv)

# ---- the vehicle's trim, handed to the autopilot -------------------------------------
set(trim_sets "")
set(veh_single "")
foreach(s IN LISTS vehicle_sets)
  list(APPEND veh_single --set ${s})
endforeach()
if(NOT trim STREQUAL "")
  set(tcsv ${OUT}/${NAME}_trim.csv)
  execute_process(COMMAND ${FMURUN} --stop 0.05 --step 0.05 --set trim_speed=${trim} ${veh_single}
                          --output-vars trim_n,trim_theta,trim_delta_r,trim_delta_s
                          --output ${tcsv} ${fmu}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "trim of ${model} at ${trim} m/s failed (${rc}): ${err}")
  endif()
  file(STRINGS ${tcsv} trows)
  list(GET trows 1 row)
  string(REPLACE "," ";" row "${row}")
  list(GET row 1 trim_n)
  list(GET row 2 trim_theta)
  list(GET row 3 trim_dr)
  list(GET row 4 trim_ds)
  set(veh_single --set trim_speed=${trim} ${veh_single})
  if(NOT system STREQUAL "")
    list(APPEND trim_sets --set vehicle.trim_speed=${trim}
         --set autopilot.delta_r_trim=${trim_dr} --set autopilot.delta_s_trim=${trim_ds}
         --set autopilot.theta_trim=${trim_theta} --set autopilot.n_nominal=${trim_n}
         --set autopilot.u_nominal=${trim} --set autopilot.speed_cmd=${trim})
  endif()
endif()

# ---- the run --------------------------------------------------------------------------
if(NOT system STREQUAL "")
  set(vs "")
  foreach(s IN LISTS vehicle_sets)
    list(APPEND vs --set vehicle.${s})
  endforeach()
  set(ov "")
  foreach(n x y z phi theta psi u v w p q r U delta_r delta_s n delta_r_actual delta_s_actual
          current_north current_east)
    list(APPEND ov vehicle.${n})
  endforeach()
  foreach(n psi_ref z_ref theta_ref U_ref cross_track active_waypoint mission_complete
          manoeuvre_phase)
    list(APPEND ov autopilot.${n})
  endforeach()
  string(REPLACE ";" "," ov "${ov}")
  set(cmd ${FMURUN} --system ${FMU_DIR}/${system} ${run_args} ${trim_sets} ${vs} ${sys_sets}
          --output-vars ${ov} --output ${csv})
else()
  set(cmd ${FMURUN} ${run_args} ${veh_single} ${sys_sets} --output ${csv} ${fmu})
endif()
string(TIMESTAMP t0 "%s")
execute_process(COMMAND ${cmd} RESULT_VARIABLE rc ERROR_VARIABLE err)
string(TIMESTAMP t1 "%s")
string(REPLACE ";" " " cmdline "${cmd}")
file(WRITE ${OUT}/${NAME}.cmd "${cmdline}\n")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fmurun exited ${rc}: ${err}\n  ${cmdline}")
endif()
math(EXPR secs "${t1} - ${t0}")
message(STATUS "${NAME}: ${title} (run ${secs} s) -> ${csv}")

# ---- figures and checks ---------------------------------------------------------------
if(NOT fig_kind STREQUAL "")
  set(cargs "")
  if(CHECK)
    set(cargs ${checks})
  endif()
  # the figures are printed by tests (CHECK) and on failure; the targets keep quiet
  execute_process(COMMAND ${FIGTOOL} ${fig_kind} ${csv} ${fig_args}
                          --out ${OUT}/${NAME}_figures.tsv --gp ${OUT}/${NAME}_figures.gp ${cargs}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE figout)
  if(CHECK OR NOT rc EQUAL 0)
    message("${figout}")
  endif()
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NAME}: manoeuvre_figures ${fig_kind} failed (${rc})")
  endif()
endif()

# ---- plots ----------------------------------------------------------------------------
if(GNUPLOT)
  set(plain ${OUT}/${NAME}.plain.csv)
  execute_process(COMMAND ${FIGTOOL} plain ${csv} ${plain} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NAME}: plain CSV failed")
  endif()
  execute_process(COMMAND ${GNUPLOT} -e "csv='${plain}'; png='${OUT}/${NAME}.png'" ${PLOT_GP}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NAME}: plot_run.gp failed: ${err}")
  endif()
  if(fig_kind MATCHES "^(turning|zigzag-h|zigzag-v|depth|survey)$")
    set(extra "")
    if(fig_kind STREQUAL "survey")
      list(FIND fig_args --waypoints i)
      math(EXPR i "${i} + 1")
      list(GET fig_args ${i} wpfile)
      list(FIND fig_args --radius i)
      math(EXPR i "${i} + 1")
      list(GET fig_args ${i} radius)
      set(extra "; wpfile='${wpfile}'; radius=${radius}")
    elseif(fig_kind MATCHES "^zigzag")
      list(FIND fig_args --angle i)
      math(EXPR i "${i} + 1")
      list(GET fig_args ${i} angle)
      set(extra "; angle=${angle}")
    endif()
    execute_process(COMMAND ${GNUPLOT} -e
      "csv='${plain}'; png='${OUT}/${NAME}_figures.png'; kind='${fig_kind}'; figs='${OUT}/${NAME}_figures.gp'; ttl='${title}'${extra}"
      ${FIG_GP} RESULT_VARIABLE rc ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "${NAME}: manoeuvre_plot.gp failed: ${err}")
    endif()
  endif()
endif()

# ---- FMI cross-check artefacts of the vehicle FMU -------------------------------------
if(CROSSCHECK)
  set(dir ${CROSSCHECK}/${model}/${NAME})
  file(REMOVE_RECURSE ${dir})
  file(MAKE_DIRECTORY ${dir})
  execute_process(COMMAND ${FIGTOOL} crosscheck ${csv} ${dir} ${model} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NAME}: cross-check files failed")
  endif()
  # experiment: from the run's arguments
  set(stop "")
  set(step "")
  set(tol 1e-6)
  list(FIND run_args --stop i)
  if(i GREATER -1)
    math(EXPR i "${i} + 1")
    list(GET run_args ${i} stop)
  endif()
  list(FIND run_args --step i)
  if(i GREATER -1)
    math(EXPR i "${i} + 1")
    list(GET run_args ${i} step)
  endif()
  list(FIND run_args --tolerance i)
  if(i GREATER -1)
    math(EXPR i "${i} + 1")
    list(GET run_args ${i} tol)
  endif()
  file(WRITE ${dir}/${model}_ref.opt
       "StartTime,0\nStopTime,${stop}\nStepSize,${step}\nRelTol,${tol}\n")
  # replay: the vehicle FMU alone, fed the recorded inputs, against the reference
  execute_process(COMMAND ${FMURUN} --stop ${stop} --step ${step} --tolerance ${tol} ${veh_single}
                          --input ${dir}/${model}_in.csv --output ${OUT}/${NAME}_replay.csv ${fmu}
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NAME}: replay of ${model}_in.csv failed: ${err}")
  endif()
  execute_process(COMMAND ${FIGTOOL} compare ${dir}/${model}_ref.csv ${OUT}/${NAME}_replay.csv
                  OUTPUT_VARIABLE cmp RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NAME}: replay comparison failed")
  endif()
  string(REGEX MATCH "largest position difference [^\n]*" cmpline "${cmp}")
  set(params "trim_speed = ${trim} m/s")
  if(trim STREQUAL "")
    set(params "none (FMU defaults)")
  endif()
  foreach(s IN LISTS vehicle_sets)
    string(APPEND params ", ${s}")
  endforeach()
  if(system STREQUAL "")
    set(how "The vehicle FMU ran alone with fmurun (scripted inputs).")
  else()
    set(how "The vehicle FMU ran in closed loop with the project's Autopilot FMU (fmurun --system ${system}); _in.csv holds the commands the autopilot sent, so the vehicle can be replayed open loop.")
  endif()
  file(WRITE ${dir}/ReadMe.txt
"${model}: ${title}

Model:       ${model}.fmu (FMI 2.0 co-simulation), built by this repository (auv_fmu).
Manoeuvre:   ${NAME} (tests/manoeuvres/scenarios/${NAME}.scn).
${how}

Parameters to set before initialization (all others at their start values):
  ${params}

Files (FMI cross-check layout):
  ${model}_in.csv   time and the FMU's inputs. Each value is held over its communication step;
                    a change at a communication point is written as two rows at the same time
                    (old value, then new), so linear interpolation reproduces the held signal.
  ${model}_ref.csv  time and the FMU's motion outputs (x y z in m, NED; phi theta psi in rad;
                    u v w in m/s, p q r in rad/s, body axes; U in m/s) at every communication point.
  ${model}_ref.opt  StartTime, StopTime, StepSize (communication step), RelTol.

Tool: fmurun (this repository), CVODE BDF inside the FMU, relative tolerance ${tol}.
Replaying ${model}_in.csv into ${model}.fmu with fmurun reproduces ${model}_ref.csv to:
  ${cmpline}
Compare positions to about 1e-3 m and angles to about 1e-4 rad; the REMUS 100 is open-loop
unstable (Munk moment), so differences in integration grow over long open-loop replays.
")
  message(STATUS "${NAME}: cross-check files in ${dir} (replay: ${cmpline})")
endif()
