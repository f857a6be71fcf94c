# Runs one scenario through the CLI, then checks the physics of the run.
#   cmake -DFMURUN=... -DFMU=... -DCSV=... -DARGS="a;b" -DCHECK=... -DCHECK_ARGS="..." -P run_scenario.cmake
execute_process(COMMAND ${FMURUN} ${ARGS} --output ${CSV} ${FMU} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fmurun exited ${rc}")
endif()
execute_process(COMMAND ${CHECK} ${CHECK_ARGS} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "scenario check failed (${rc})")
endif()
