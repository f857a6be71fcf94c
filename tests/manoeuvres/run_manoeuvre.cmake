# Runs one manoeuvre scenario (tests/manoeuvres/scenarios/NAME.scn) and computes its figures.
#   cmake -DSCENARIO=... -DNAME=... -DOUT=dir -DFMURUN=... -DFIGTOOL=... -DFMU_DIR=build/fmu
#         -DAP_RESOURCES=src/autopilot_fmu/resources [-DCHECK=ON] [-DGNUPLOT=... -DPLOT_GP=...
#         -DFIG_GP=...] [-DCROSSCHECK=build/crosscheck -DTOOL_VERSION=x.y.z]
#         -P run_manoeuvre.cmake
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
#   output NAME...           further vehicle outputs in the CSV of a system run (wave_elevation)
#   figures KIND ARGS...     manoeuvre_figures KIND RUN.csv ARGS (@RESOURCES@ = AP_RESOURCES)
#   check SPEC               with CHECK=ON: manoeuvre_figures --check SPEC
# Outputs in OUT: NAME.csv (the run), NAME.plain.csv (single-FMU names), NAME_figures.tsv,
# NAME_figures.gp, NAME.png (plot_run.gp) and NAME_figures.png (manoeuvre_plot.gp) when
# gnuplot is given; with CROSSCHECK the FMI cross-check files of the vehicle FMU in
# CROSSCHECK/NAME/fmus/2.0/cs/linux64/auv_fmu/TOOL_VERSION/MODEL and NAME_replay.csv in OUT.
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
set(extra_out "")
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
  elseif(key STREQUAL "output")
    list(APPEND extra_out ${words})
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
# the vehicle's inputs, from the description the FMU was packed with (build/fmu/MODEL/):
# recorded in every run, so that a cross-check _in.csv carries each of them
set(inputs "")
if(EXISTS ${FMU_DIR}/${model}/modelDescription.xml)
  file(READ ${FMU_DIR}/${model}/modelDescription.xml md)
  string(REPLACE ";" " " md "${md}") # entities such as &apos; would split the CMake list
  string(REGEX MATCHALL "<ScalarVariable name=\"[^\"]+\"[^>]*causality=\"input\"" ins "${md}")
  foreach(m IN LISTS ins)
    string(REGEX REPLACE "^<ScalarVariable name=\"([^\"]+)\".*$" "\\1" m "${m}")
    list(APPEND inputs ${m})
  endforeach()
endif()
if(inputs STREQUAL "")
  set(inputs delta_r delta_s delta_b n current_north current_east current_down)
endif()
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
  foreach(n x y z phi theta psi u v w p q r U delta_r_actual delta_s_actual ${inputs}
          ${extra_out})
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
# One tree per manoeuvre in the layout of the FMI cross-check repository,
#   CROSSCHECK/NAME/fmus/2.0/cs/linux64/auv_fmu/TOOL_VERSION/MODEL/
#     MODEL.fmu  MODEL_in.csv  MODEL_ref.csv  MODEL_ref.opt  README.txt
# (one model directory per FMU name is all that layout allows, hence a tree per manoeuvre).
if(CROSSCHECK)
  if(NOT DEFINED TOOL_VERSION)
    message(FATAL_ERROR "run_manoeuvre.cmake: -DTOOL_VERSION=... missing (with CROSSCHECK)")
  endif()
  set(dir ${CROSSCHECK}/${NAME}/fmus/2.0/cs/linux64/auv_fmu/${TOOL_VERSION}/${model})
  file(REMOVE_RECURSE ${CROSSCHECK}/${NAME})
  file(MAKE_DIRECTORY ${dir})
  file(COPY_FILE ${fmu} ${dir}/${model}.fmu)
  string(REPLACE ";" "," in_arg "${inputs}")
  execute_process(COMMAND ${FIGTOOL} crosscheck ${csv} ${dir} ${model} ${in_arg}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE xcout)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NAME}: cross-check files failed")
  endif()
  string(REGEX MATCH "OutputIntervalLength ([^\n]*)" _ "${xcout}")
  set(interval ${CMAKE_MATCH_1})
  # experiment: from the run's arguments
  set(start 0)
  set(stop "")
  set(step "")
  set(tol 1e-6)
  foreach(opt start stop step tolerance)
    list(FIND run_args --${opt} i)
    if(i GREATER -1)
      math(EXPR i "${i} + 1")
      list(GET run_args ${i} val)
      if(opt STREQUAL "tolerance")
        set(tol ${val})
      else()
        set(${opt} ${val})
      endif()
    endif()
  endforeach()
  if(stop STREQUAL "" OR step STREQUAL "")
    message(FATAL_ERROR "${SCENARIO}: a cross-check needs --stop and --step in its 'run' line")
  endif()
  file(WRITE ${dir}/${model}_ref.opt
       "StartTime, ${start}\nStopTime, ${stop}\nStepSize, ${step}\nRelTol, ${tol}\nOutputIntervalLength, ${interval}\n")
  # The start values the run set: parameters go to the README; inputs (a constant current)
  # are already columns of _in.csv and must not be set twice.
  set(params "")
  if(NOT trim STREQUAL "")
    list(APPEND params trim_speed=${trim})
  endif()
  set(all_sets ${vehicle_sets})
  if(system STREQUAL "")
    # the vehicle ran alone: the 'set' lines were its own start values
    foreach(s IN LISTS sys_sets)
      if(NOT s STREQUAL "--set")
        list(APPEND all_sets ${s})
      endif()
    endforeach()
  endif()
  foreach(s IN LISTS all_sets)
    string(REGEX MATCH "^[^=]+" pname "${s}")
    list(FIND inputs ${pname} i)
    if(i EQUAL -1)
      list(APPEND params ${s})
    endif()
  endforeach()
  # replay: the vehicle FMU alone, only what the cross-check files give, against the reference
  set(replay_sets "")
  set(param_lines "")
  foreach(s IN LISTS params)
    list(APPEND replay_sets --set ${s})
    string(APPEND param_lines "    ${s}\n")
  endforeach()
  if(param_lines STREQUAL "")
    set(param_lines "    (none: every parameter at its start value)\n")
  endif()
  set(replay ${OUT}/${NAME}_replay.csv)
  execute_process(COMMAND ${FMURUN} --start ${start} --stop ${stop} --step ${step}
                          --tolerance ${tol} ${replay_sets} --input ${dir}/${model}_in.csv
                          --output ${replay} ${dir}/${model}.fmu
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NAME}: replay of ${model}_in.csv failed: ${err}")
  endif()
  # The replay is the same FMU fed the same doubles at the same communication points, so it
  # must give the reference to the last bit; 1e-9 m / rad leaves room for nothing but noise
  # (a single wrong input sample grows far beyond it in an open-loop unstable vehicle).
  execute_process(COMMAND ${FIGTOOL} compare ${dir}/${model}_ref.csv ${replay} 1e-9 1e-9
                  OUTPUT_VARIABLE cmp RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${NAME}: the replay of the cross-check files differs from "
                        "${model}_ref.csv:\n${cmp}")
  endif()
  string(REGEX MATCH "largest position difference [^\n]*" cmpline "${cmp}")
  if(system STREQUAL "")
    set(how "The vehicle FMU ran alone with fmurun (scripted inputs).")
  else()
    set(how "The vehicle FMU ran in closed loop with the project's Autopilot FMU
(fmurun --system ${system}, master and step as in ${model}_ref.opt). ${model}_in.csv holds
the commands the autopilot sent (and the constant current), so the vehicle is replayed
open loop from it.")
  endif()
  file(STRINGS ${dir}/${model}_in.csv in_header LIMIT_COUNT 1)
  string(REPLACE "\"" "" in_header "${in_header}")
  string(REPLACE "," ";" in_header "${in_header}")
  list(REMOVE_AT in_header 0)
  list(JOIN in_header " " input_list)
  file(WRITE ${dir}/README.txt
"${model}: ${title}

Model:       ${model}.fmu (FMI 2.0 co-simulation, linux64), exported by auv_fmu ${TOOL_VERSION}.
Manoeuvre:   ${NAME} (tests/manoeuvres/scenarios/${NAME}.scn of the auv_fmu repository).
${how}

Start values to set before initialization (SI units; every other variable keeps the start
value of the modelDescription):
${param_lines}
Files (FMI cross-check layout, fmus/2.0/cs/linux64/auv_fmu/${TOOL_VERSION}/${model}):
  ${model}.fmu      the FMU.
  ${model}_in.csv   time and the FMU inputs the run used: ${input_list}.
                    One row per communication point: the value is the one set at that point
                    and held over the step that follows (co-simulation inputs are constant
                    within a step). Sampled at the communication points the file is exact;
                    linear interpolation between rows is only an approximation inside a step.
  ${model}_ref.csv  time and outputs: x y z (m, NED), phi theta psi (rad, zyx Euler), u (m/s,
                    body x), q r (rad/s, body pitch and yaw rates), U (m/s through the water),
                    every OutputIntervalLength s (a multiple of the communication step; the
                    reference is thinned to stay under the rules' 1 MB) and at StopTime.
  ${model}_ref.opt  StartTime, StopTime, StepSize (the communication step), RelTol (CVODE
                    relative tolerance, parameter rtol of the FMU, set by fmi2SetupExperiment),
                    OutputIntervalLength.
Numbers are written in the shortest form that reads back as the same double.

Reference tool: fmurun (auv_fmu), CVODE BDF inside the FMU. Replaying ${model}_in.csv into
${model}.fmu with fmurun, with the start values above and the settings of ${model}_ref.opt,
gives ${model}_ref.csv to the last bit:
  ${cmpline}
Another importer that sets the inputs at the communication points gets the same doubles;
compare positions to about 1e-3 m and angles to about 1e-4 rad all the same: REMUS 100 is
open-loop unstable (Munk moment), so any difference in the inputs grows over a long
open-loop replay.
")
  message(STATUS "${NAME}: cross-check files in ${dir} (replay: ${cmpline})")
endif()
