# Scenario tests: the vehicle FMU run through the fmurun CLI, checked against physics by
# scenario_check (never against numbers an earlier run printed), plus the README's demo.
if(NOT TARGET REMUS100_fmu OR NOT TARGET fmurun)
  return()
endif()
add_executable(scenario_check scenario_check.c ${CMAKE_SOURCE_DIR}/tests/unit/testcheck.c)
target_include_directories(scenario_check PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit)
target_link_libraries(scenario_check PRIVATE m)

set(SC_FMU ${AUV_FMU_ROOT}/REMUS100.fmu)
set(SC_OUT ${CMAKE_CURRENT_BINARY_DIR}/out)
file(MAKE_DIRECTORY ${SC_OUT})

# add_scenario(NAME ARGS <fmurun args...> CHECK <scenario_check args...>); @CSV@ in CHECK is
# the run's CSV.
function(add_scenario name)
  cmake_parse_arguments(S "" "" "ARGS;CHECK" ${ARGN})
  set(csv ${SC_OUT}/${name}.csv)
  list(TRANSFORM S_CHECK REPLACE "@CSV@" ${csv})
  list(TRANSFORM S_CHECK REPLACE "@OUT@" ${SC_OUT})
  string(REPLACE ";" "\\;" args "${S_ARGS}")
  string(REPLACE ";" "\\;" check "${S_CHECK}")
  add_test(NAME scenario.${name}
    COMMAND ${CMAKE_COMMAND} -DFMURUN=$<TARGET_FILE:fmurun> -DFMU=${SC_FMU} -DCSV=${csv}
            -DARGS=${args} -DCHECK=$<TARGET_FILE:scenario_check> -DCHECK_ARGS=${check}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/run_scenario.cmake)
endfunction()

# A symmetric REMUS 100: neutral (B = W), CG on the centre line (zg = 0), no propeller
# torque. Its straight and level turning runs are exact invariant motions, so the checks
# below are exact physics.
set(SYM --set B=299 --set zg=0 --set Kprop=0)

# Trimmed run (the real, 7 N positive, heeling REMUS) stays in its steady state, and moves
# at the requested speed over ground.
add_scenario(remus_trim_steady ARGS --stop 60 --step 0.5 --set trim_speed=1.54
             CHECK steady @CSV@ 1.54)
# 1500 rpm from rest: u tends to the root of T = -Xuu u|u| with Prestero's T = 3.86 N at
# 1500 rpm and Xuu = -1.62 kg/m: u = sqrt(3.86/1.62) = 1.5436048 m/s. The check is to 1e-6 m/s,
# so the solver runs at 1e-8: at the default 1e-6 its error in u is a few tolerances
# (Adams' long steps near the steady state: +-5e-6 m/s), the size of the check itself.
add_scenario(remus_straight_speed ARGS --stop 200 --step 1 --tolerance 1e-8 ${SYM} --set n=1500rpm
             CHECK speed @CSV@ u 1.5436048 1e-6)
# Positive rudder turns to port (r < 0), the track closes into a circle.
add_scenario(remus_turning_circle ARGS --stop 200 --step 0.1 ${SYM} --set trim_speed=1.54
             --set delta_r=10deg CHECK circle @CSV@ 100 -1)
# +10 deg and -10 deg rudder give mirrored runs.
add_scenario(remus_turn_port ARGS --stop 60 --step 0.5 --tolerance 1e-9 ${SYM}
             --set trim_speed=1.54 --set delta_r=10deg CHECK speed @CSV@ time 60 0)
add_scenario(remus_turn_starboard ARGS --stop 60 --step 0.5 --tolerance 1e-9 ${SYM}
             --set trim_speed=1.54 --set delta_r=-10deg
             CHECK mirror @OUT@/remus_turn_port.csv @CSV@ 1e-5)
set_tests_properties(scenario.remus_turn_port PROPERTIES FIXTURES_SETUP turn_port)
set_tests_properties(scenario.remus_turn_starboard PROPERTIES FIXTURES_REQUIRED turn_port)

# README's main job: the default REMUS 100 manoeuvre -> build/demo/*.csv + *.png. REMUS 100
# (Prestero's coefficients) is open-loop unstable in both planes, so the manoeuvre is flown
# by the autopilot FMU: start in trim at 1.54 m/s and 2 m depth, then turn to 180 deg and
# change depth to 8 m, in the SSP system vehicle + autopilot (fmu/ssp).
set(DEMO_DIR ${CMAKE_BINARY_DIR}/demo)
set(DEMO_VARS vehicle.x,vehicle.y,vehicle.z,vehicle.phi,vehicle.theta,vehicle.psi,vehicle.u,vehicle.v,vehicle.w,vehicle.p,vehicle.q,vehicle.r,vehicle.U,vehicle.delta_r_actual,vehicle.delta_s_actual,vehicle.n,autopilot.delta_r,autopilot.delta_s)
# The manoeuvre's options, also for portable.wine_fmurun (the same run by fmurun.exe).
set(AUV_DEMO_ARGS --stop 60 --set vehicle.z0=2 --set autopilot.depth_cmd=8 --set autopilot.heading_cmd=180deg
    --output-vars ${DEMO_VARS} CACHE INTERNAL "fmurun options of the default manoeuvre (target demo)")
add_custom_target(demo
  COMMAND ${CMAKE_COMMAND} -E make_directory ${DEMO_DIR}
  COMMAND $<TARGET_FILE:fmurun> --system ${CMAKE_BINARY_DIR}/fmu/REMUS100_autopilot.ssp
          ${AUV_DEMO_ARGS}
          --output ${DEMO_DIR}/remus100_manoeuvre.csv --plot ${DEMO_DIR}/remus100_manoeuvre.png
  COMMAND ${CMAKE_COMMAND} -E echo "REMUS 100 manoeuvre (turn to 180 deg, 2 m -> 8 m depth, autopilot):"
  COMMAND ${CMAKE_COMMAND} -E echo "  CSV:  ${DEMO_DIR}/remus100_manoeuvre.csv"
  COMMAND ${CMAKE_COMMAND} -E echo "  plot: ${DEMO_DIR}/remus100_manoeuvre.png"
  DEPENDS fmurun ssp
  VERBATIM)

# The open-loop version of the same kind of manoeuvre (trim fins, a stern-plane pulse, a port
# turn) for users without the autopilot: it shows the open-loop instability.
add_custom_target(demo_open_loop
  COMMAND ${CMAKE_COMMAND} -E make_directory ${DEMO_DIR}
  COMMAND $<TARGET_FILE:fmurun> --stop 60 --step 0.1 --set trim_speed=1.54 --set z0=5
          --input ${CMAKE_CURRENT_SOURCE_DIR}/remus100_manoeuvre_in.csv
          --output ${DEMO_DIR}/remus100_open_loop.csv --plot ${DEMO_DIR}/remus100_open_loop.png
          ${SC_FMU}
  COMMAND ${CMAKE_COMMAND} -E echo "open loop: ${DEMO_DIR}/remus100_open_loop.csv, .png"
  DEPENDS fmurun REMUS100_fmu
  VERBATIM)
