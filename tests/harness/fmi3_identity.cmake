# harness.fmi3_<model>: fmurun gives the same CSV, byte for byte, for an FMU's FMI 3.0 file as for
# its FMI 2.0 file (both carry the same binary, so any difference is the host's): a
# co-simulation run with --set values of every type, one with an input file and, for a
# vehicle, a Model Exchange run (--me).
#   cmake -DFMURUN=... -DFMU2=<build>/fmu/X.fmu -DFMU3=<build>/fmu/X-fmi3.fmu -DKIND=vehicle|autopilot
#         -DWORK=dir -P fmi3_identity.cmake
foreach(v FMURUN FMU2 FMU3 KIND WORK)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "fmi3_identity.cmake: -D${v}=... missing")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

if(KIND STREQUAL "vehicle")
  # Float64 (with a display unit), Int32, Boolean and String parameters and outputs; a
  # tolerance other than the FMU's default, which must reach it
  set(cs_args --stop 20 --step 0.05 --tolerance 1e-8 --set trim_speed=1.54 --set delta_r=10deg --set wave_seed=3
      --set enable_crossflow=true --set coefficient_file=)
  set(cs_vars --output-vars x,y,z,psi,u,FZ_hydrostatics,wave_seed,enable_crossflow,coefficient_file)
  set(me_args --me --stop 5 --step 0.01 --set trim_speed=1.54 --set delta_s=-5deg)
  file(WRITE ${WORK}/input.csv "time,delta_r,delta_s\n0,0,0\n2,0.1,0\n2,0.1,-0.05\n6,-0.1,0.05\n")
  set(in_args --stop 8 --step 0.05 --set trim_speed=1.54 --input ${WORK}/input.csv)
else()
  set(cs_args --stop 20 --step 0.05 --set z=1 --set psi=0.3 --set U=1.2 --set theta=0.05)
  set(cs_vars)
  set(me_args)
  file(WRITE ${WORK}/input.csv "time,z,psi,U\n0,0,0,1.5\n5,2,0.2,1.5\n10,4,0.5,1.4\n")
  set(in_args --stop 12 --step 0.05 --input ${WORK}/input.csv)
endif()

set(runs cs in)
if(me_args)
  list(APPEND runs me)
endif()
foreach(run ${runs})
  if(run STREQUAL "cs")
    set(args ${cs_args} ${cs_vars})
  elseif(run STREQUAL "in")
    set(args ${in_args})
  else()
    set(args ${me_args})
  endif()
  foreach(version 2 3)
    set(out ${WORK}/${run}_fmi${version}.csv)
    execute_process(COMMAND ${FMURUN} ${args} --output ${out} ${FMU${version}}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE log ERROR_VARIABLE log)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "fmurun ${args} ${FMU${version}} failed (${rc}):\n${log}")
    endif()
  endforeach()
  file(READ ${WORK}/${run}_fmi2.csv a)
  file(READ ${WORK}/${run}_fmi3.csv b)
  string(LENGTH "${a}" n)
  if(n LESS 2000)
    message(FATAL_ERROR "${run}: the FMI 2.0 run wrote only ${n} bytes")
  endif()
  if(NOT a STREQUAL b)
    message(FATAL_ERROR "${run}: the FMI 3.0 FMU's CSV differs from the FMI 2.0 FMU's "
                        "(${WORK}/${run}_fmi2.csv, ${WORK}/${run}_fmi3.csv)")
  endif()
  message(STATUS "${run}: ${n} bytes, the same for FMI 2.0 and FMI 3.0")
endforeach()
