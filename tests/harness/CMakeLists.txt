# The host's tests (fmurun and libfmurun are src/fmurun): test FMUs (testfmu/) packed by
# fmuzip, and the harness.* tests. Nothing here links the vehicle model: the harness knows
# FMI from the host side only.
# ---- the test FMUs ----

set(FR_TESTFMU_DIR ${CMAKE_CURRENT_BINARY_DIR}/testfmu)
# fr_add_test_fmu(ID [defines...]): testfmu/oscillator.c over the FMI framework (src/fmi) as
# modelIdentifier ID, unpacked in testfmu/ID/ and zipped to testfmu/ID.fmu.
function(fr_add_test_fmu id)
  set(dir ${FR_TESTFMU_DIR}/${id})
  add_library(testfmu_${id} SHARED testfmu/oscillator.c)
  target_include_directories(testfmu_${id} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_compile_definitions(testfmu_${id} PRIVATE TESTFMU_ID="${id}" ${ARGN})
  target_link_libraries(testfmu_${id} PRIVATE auv_fmi2_functions auv_fmi_common m)
  if(NOT AUV_SANITIZE) # the sanitizer runtimes are resolved from the host process
    target_link_options(testfmu_${id} PRIVATE -Wl,--no-undefined)
  endif()
  set_target_properties(testfmu_${id} PROPERTIES PREFIX "" OUTPUT_NAME ${id} C_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${dir}/binaries/linux64)
  set(MODEL_IDENTIFIER ${id})
  configure_file(testfmu/modelDescription.xml ${dir}/modelDescription.xml @ONLY)
  configure_file(testfmu/resources/value.txt ${dir}/resources/value.txt COPYONLY)
  add_custom_command(OUTPUT ${FR_TESTFMU_DIR}/${id}.fmu
    COMMAND fmuzip ${FR_TESTFMU_DIR}/${id}.fmu ${dir}
    DEPENDS fmuzip testfmu_${id} ${dir}/modelDescription.xml ${dir}/resources/value.txt VERBATIM)
  add_custom_target(testfmu_${id}_fmu ALL DEPENDS ${FR_TESTFMU_DIR}/${id}.fmu)
endfunction()
fr_add_test_fmu(Oscillator)
fr_add_test_fmu(NoDoStep)
fr_add_test_fmu(WrongVersion FMIC_FMI_VERSION="1.0")
# NoDoStep lacks fmi2DoStep: its version script keeps the symbol inside.
target_link_options(testfmu_NoDoStep PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/testfmu/nodostep.map)
set_target_properties(testfmu_NoDoStep PROPERTIES LINK_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/testfmu/nodostep.map)

# fr_add_test_fmu3(ID [defines...]): the same oscillator as an FMI 3.0 FMU (the binary exports
# the fmi2 and fmi3 functions; testfmu/modelDescription3.xml, binaries/x86_64-linux/).
function(fr_add_test_fmu3 id)
  set(dir ${FR_TESTFMU_DIR}/${id})
  add_library(testfmu_${id} SHARED testfmu/oscillator.c)
  target_include_directories(testfmu_${id} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_compile_definitions(testfmu_${id} PRIVATE TESTFMU_ID="${id}" ${ARGN})
  target_link_libraries(testfmu_${id} PRIVATE auv_fmi2_functions auv_fmi3_functions auv_fmi_common m)
  if(NOT AUV_SANITIZE)
    target_link_options(testfmu_${id} PRIVATE -Wl,--no-undefined)
  endif()
  set_target_properties(testfmu_${id} PROPERTIES PREFIX "" OUTPUT_NAME ${id} C_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${dir}/binaries/x86_64-linux)
  set(MODEL_IDENTIFIER ${id})
  configure_file(testfmu/modelDescription3.xml ${dir}/modelDescription.xml @ONLY)
  configure_file(testfmu/resources/value.txt ${dir}/resources/value.txt COPYONLY)
  add_custom_command(OUTPUT ${FR_TESTFMU_DIR}/${id}.fmu
    COMMAND fmuzip ${FR_TESTFMU_DIR}/${id}.fmu ${dir}
    DEPENDS fmuzip testfmu_${id} ${dir}/modelDescription.xml ${dir}/resources/value.txt VERBATIM)
  add_custom_target(testfmu_${id}_fmu ALL DEPENDS ${FR_TESTFMU_DIR}/${id}.fmu)
endfunction()
fr_add_test_fmu3(Oscillator3)
fr_add_test_fmu3(NoDoStep3)
# NoDoStep3 lacks fmi3DoStep, as NoDoStep lacks fmi2DoStep.
target_link_options(testfmu_NoDoStep3 PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/testfmu/nodostep3.map)
set_target_properties(testfmu_NoDoStep3 PROPERTIES LINK_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/testfmu/nodostep3.map)

# The system runner's test FMU (fmurun --system): testfmu/integrator.c, x' = g*u stepped
# exactly, with x and u in UNIT (FACTOR m; display unit DISPLAY = 1000 UNIT).
function(fr_add_integrator_fmu id unit factor display)
  set(dir ${FR_TESTFMU_DIR}/${id})
  add_library(testfmu_${id} SHARED testfmu/integrator.c)
  target_include_directories(testfmu_${id} PRIVATE ${CMAKE_SOURCE_DIR}/src)
  target_compile_definitions(testfmu_${id} PRIVATE TESTFMU_ID="${id}")
  target_link_libraries(testfmu_${id} PRIVATE auv_fmi2_functions auv_fmi_common m)
  if(NOT AUV_SANITIZE)
    target_link_options(testfmu_${id} PRIVATE -Wl,--no-undefined)
  endif()
  set_target_properties(testfmu_${id} PROPERTIES PREFIX "" OUTPUT_NAME ${id} C_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${dir}/binaries/linux64)
  set(MODEL_IDENTIFIER ${id})
  set(X_UNIT ${unit})
  set(X_FACTOR ${factor})
  set(X_DISPLAY ${display})
  configure_file(testfmu/integrator.xml ${dir}/modelDescription.xml @ONLY)
  add_custom_command(OUTPUT ${FR_TESTFMU_DIR}/${id}.fmu
    COMMAND fmuzip ${FR_TESTFMU_DIR}/${id}.fmu ${dir}
    DEPENDS fmuzip testfmu_${id} ${dir}/modelDescription.xml VERBATIM)
  add_custom_target(testfmu_${id}_fmu ALL DEPENDS ${FR_TESTFMU_DIR}/${id}.fmu)
endfunction()
fr_add_integrator_fmu(Integrator m 1 mm)
fr_add_integrator_fmu(IntegratorKm km 1000 m)

# ---- tests ----
# What the test programs share: files, running fmurun, and the project's CHECK
# (tests/unit/testcheck.h; the harness tests do not link the vehicle model).
add_library(fr_check_util STATIC tests/check_util.c)
target_include_directories(fr_check_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/tests ${CMAKE_SOURCE_DIR}/tests/unit)
add_executable(harness_check tests/harness_check.c)
target_link_libraries(harness_check PRIVATE fr_check_util auv_zipwrite m)
add_executable(harness_lib_test tests/harness_lib_test.c)
target_link_libraries(harness_lib_test PRIVATE fr_check_util fmurun_lib auv_zipwrite)

set(FR_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
set(FR_CLI_TESTS
  cli_help cli_usage_errors system_missing_file
  timing_exact default_experiment free_response damped_response
  input_ramp input_events set_display_units set_errors discard log_fmi_calls resource_uri plot
  zip_traversal zip_absolute zip_symlink zip_lying_size zip_declared_huge zip_ratio_bomb
  zip_too_many_entries zip_duplicate zip_backslash zip_not_a_zip zip_missing_description zip_missing_binary
  md_not_xml md_wrong_version md_missing_model_identifier md_duplicate_vr md_unknown_causality
  md_bad_combination md_no_cosimulation missing_symbol wrong_version interrupt
  fmi3_same_as_fmi2 fmi3_discard fmi3_log_fmi_calls fmi3_missing_symbol)
foreach(t ${FR_CLI_TESTS})
  add_test(NAME harness.${t}
    COMMAND harness_check ${t} $<TARGET_FILE:fmurun> ${FR_TESTFMU_DIR} ${FR_WORK}/${t})
endforeach()
add_test(NAME harness.lib COMMAND harness_lib_test ${FR_WORK}/lib)

# fmurun --system: systems of the Integrator FMUs against closed-form master recurrences,
# malformed .ssd/.ssp files, usage (tests/system_check.c).
add_executable(system_check tests/system_check.c)
target_link_libraries(system_check PRIVATE fr_check_util auv_zipwrite m)
set(FR_SYSTEM_TESTS loop_jacobi loop_gauss_seidel loop_order chain default_columns ssp discard
  bad_xml missing_component unknown_connector causality_mismatch type_mismatch structure_errors
  binding_errors ssp_hostile usage)
foreach(t ${FR_SYSTEM_TESTS})
  add_test(NAME harness.system.${t}
    COMMAND system_check ${t} $<TARGET_FILE:fmurun> ${FR_TESTFMU_DIR} ${FR_WORK}/system_${t})
endforeach()
# The project's REMUS 100 + Autopilot system (fmu/ssp, target ssp) through fmurun --system.
if(TARGET ssp)
  add_test(NAME harness.system.remus_autopilot
    COMMAND system_check remus_autopilot $<TARGET_FILE:fmurun> ${FR_TESTFMU_DIR} ${FR_WORK}/system_remus_autopilot)
  set_tests_properties(harness.system.remus_autopilot PROPERTIES
    ENVIRONMENT "SYSTEM_CHECK_SSP=${CMAKE_BINARY_DIR}/fmu/REMUS100_autopilot.ssp")
endif()

# fmurun --me (Model Exchange with fmurun's own RK4/Euler) against co-simulation on REMUS 100.
add_executable(me_check tests/me_check.c)
target_link_libraries(me_check PRIVATE fr_check_util m)
if(TARGET REMUS100_fmu)
  add_test(NAME harness.me_remus COMMAND me_check $<TARGET_FILE:fmurun> ${AUV_FMU_ROOT}/REMUS100.fmu
           ${FR_TESTFMU_DIR}/Oscillator.fmu ${FR_WORK}/me_remus)
  # fmurun --me on a Model Exchange only FMU (REMUS100 without its <CoSimulation>)
  add_test(NAME harness.me_only COMMAND ${CMAKE_COMMAND} -DFMURUN=$<TARGET_FILE:fmurun>
           -DFMUZIP=$<TARGET_FILE:fmuzip> -DTREE=${AUV_FMU_ROOT}/REMUS100
           -DFMU=${AUV_FMU_ROOT}/REMUS100.fmu -DWORK=${FR_WORK}/me_only
           -P ${CMAKE_CURRENT_SOURCE_DIR}/me_only.cmake)
endif()

# FMI 3.0: each FMU's 3.0 file gives the CSV of its 2.0 file byte for byte (co-simulation,
# an input file, --me); the FMI 3.0 REMUS100 without <CoSimulation> runs with --me; broken
# 3.0 FMUs are refused as their 2.0 counterparts are; a system that mixes the versions
# gives the all-2.0 system's CSV.
set(_fr_fmi3_models REMUS100 vehicle NPSAUV2 vehicle Autopilot autopilot)
while(_fr_fmi3_models)
  list(POP_FRONT _fr_fmi3_models _m _kind)
  if(TARGET ${_m}_fmu3)
    string(TOLOWER ${_m} _lm)
    add_test(NAME harness.fmi3_${_lm} COMMAND ${CMAKE_COMMAND} -DFMURUN=$<TARGET_FILE:fmurun>
             -DFMU2=${AUV_FMU_ROOT}/${_m}.fmu -DFMU3=${AUV_FMU_ROOT}/${_m}-fmi3.fmu -DKIND=${_kind}
             -DWORK=${FR_WORK}/fmi3_${_lm} -P ${CMAKE_CURRENT_SOURCE_DIR}/fmi3_identity.cmake)
  endif()
endwhile()
if(TARGET REMUS100_fmu3)
  add_test(NAME harness.fmi3_me_only COMMAND ${CMAKE_COMMAND} -DFMURUN=$<TARGET_FILE:fmurun>
           -DFMUZIP=$<TARGET_FILE:fmuzip> -DTREE=${AUV_FMU_ROOT}/REMUS100-fmi3
           -DFMU=${AUV_FMU_ROOT}/REMUS100-fmi3.fmu -DWORK=${FR_WORK}/fmi3_me_only
           -P ${CMAKE_CURRENT_SOURCE_DIR}/me_only.cmake)
  add_test(NAME harness.fmi3_errors COMMAND ${CMAKE_COMMAND} -DFMURUN=$<TARGET_FILE:fmurun>
           -DTREE2=${AUV_FMU_ROOT}/REMUS100 -DTREE3=${AUV_FMU_ROOT}/REMUS100-fmi3
           -DFMI2_ONLY_SO=$<TARGET_FILE:testfmu_Oscillator> -DWORK=${FR_WORK}/fmi3_errors
           -P ${CMAKE_CURRENT_SOURCE_DIR}/fmi3_errors.cmake)
endif()
if(TARGET ssp AND TARGET REMUS100_fmu3 AND TARGET Autopilot_fmu3)
  add_test(NAME harness.fmi3_system_mixed COMMAND ${CMAKE_COMMAND} -DFMURUN=$<TARGET_FILE:fmurun>
           -DFMUZIP=$<TARGET_FILE:fmuzip> -DSSD=${CMAKE_SOURCE_DIR}/fmu/ssp/SystemStructure.ssd
           -DFMU_DIR=${AUV_FMU_ROOT} -DSSP=${CMAKE_BINARY_DIR}/fmu/REMUS100_autopilot.ssp
           -DWORK=${FR_WORK}/fmi3_system_mixed -P ${CMAKE_CURRENT_SOURCE_DIR}/fmi3_system.cmake)
endif()

# fmurun --sweep: per-row files against single runs and closed forms, --jobs 1/3/64 alike,
# the summary, parts of a table (--rows), a failing row, bad tables, unit columns; remus: the vehicle FMU in 2 threads.
add_executable(sweep_check tests/sweep_check.c)
target_link_libraries(sweep_check PRIVATE fr_check_util m)
foreach(t rows_match_single jobs_identical summary rows failing_row bad_table units)
  add_test(NAME harness.sweep.${t}
    COMMAND sweep_check ${t} $<TARGET_FILE:fmurun> ${FR_TESTFMU_DIR} ${FR_WORK}/sweep_${t})
endforeach()
if(TARGET REMUS100_fmu)
  add_test(NAME harness.sweep.remus
    COMMAND sweep_check remus $<TARGET_FILE:fmurun> ${FR_TESTFMU_DIR} ${FR_WORK}/sweep_remus)
  set_tests_properties(harness.sweep.remus PROPERTIES
    ENVIRONMENT "SWEEP_CHECK_REMUS=${AUV_FMU_ROOT}/REMUS100.fmu")
endif()

# Beyond one machine (scaleout/): a table run in parts with fmurun --sweep --rows, on Dask
# (dask_sweep.py) and as a Slurm array job (slurm_sweep.sbatch), merged by sweep_merge.py,
# against a single-machine sweep byte for byte (scaleout/test_scaleout.py). Debian's
# python3 first: python3-distributed is installed for it. A case that cannot run here
# (no Dask, no Slurm, not root for slurmd) is reported skipped with its reason.
install(PROGRAMS scaleout/dask_sweep.py scaleout/sweep_merge.py scaleout/slurm_sweep.sbatch
        DESTINATION ${CMAKE_INSTALL_DATADIR}/fmurun/scaleout)
find_program(FR_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT FR_PYTHON3)
  find_program(FR_PYTHON3 python3)
endif()
if(TARGET REMUS100_fmu AND FR_PYTHON3)
  foreach(t dask_parts dask_scheduler dask_killed_worker dask_lost_part slurm_script slurm_cluster)
    add_test(NAME harness.scaleout.${t}
      COMMAND ${FR_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/scaleout/test_scaleout.py ${t} $<TARGET_FILE:fmurun>
              ${AUV_FMU_ROOT}/REMUS100.fmu ${FR_WORK}/scaleout_${t})
    set_tests_properties(harness.scaleout.${t} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
    # a local cluster or Slurm daemons take seconds to start: out of the -LE slow loop
    if(NOT t STREQUAL slurm_script)
      set_tests_properties(harness.scaleout.${t} PROPERTIES LABELS slow)
    endif()
  endforeach()
elseif(NOT FR_PYTHON3)
  message(WARNING "python3 not found: the harness.scaleout.* tests are not defined")
endif()

# The same cases with fmurun under valgrind: no invalid access, no definite leak, on the
# happy path and on the refusal paths (valgrind's own exit code 99 fails the check).
find_program(FR_VALGRIND valgrind)
# valgrind cannot run a sanitizer-instrumented program (both replace the allocator)
if(FR_VALGRIND AND NOT AUV_SANITIZE)
  foreach(t discard log_fmi_calls zip_symlink zip_lying_size md_wrong_version zip_missing_binary
          fmi3_discard fmi3_log_fmi_calls)
    add_test(NAME harness.valgrind.${t}
      COMMAND harness_check ${t} $<TARGET_FILE:fmurun> ${FR_TESTFMU_DIR} ${FR_WORK}/valgrind_${t})
    set_tests_properties(harness.valgrind.${t} PROPERTIES ENVIRONMENT
      "HARNESS_WRAPPER=${FR_VALGRIND} --quiet --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect")
  endforeach()
  foreach(t loop_gauss_seidel discard ssp_hostile causality_mismatch)
    add_test(NAME harness.valgrind.system_${t}
      COMMAND system_check ${t} $<TARGET_FILE:fmurun> ${FR_TESTFMU_DIR} ${FR_WORK}/valgrind_system_${t})
    set_tests_properties(harness.valgrind.system_${t} PROPERTIES ENVIRONMENT
      "HARNESS_WRAPPER=${FR_VALGRIND} --quiet --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect")
  endforeach()
else()
  message(WARNING "valgrind not found: the harness.valgrind.* tests are not defined")
endif()

# Label slow whatever takes seconds (everything under valgrind, REMUS 100 through Model
# Exchange with two step sizes), so that `ctest -LE slow` is the quick developer loop.
get_property(_fr_tests DIRECTORY PROPERTY TESTS)
foreach(t IN LISTS _fr_tests)
  if(t MATCHES "^harness\\.valgrind\\." OR t STREQUAL "harness.me_remus")
    set_property(TEST ${t} APPEND PROPERTY LABELS slow)
  endif()
endforeach()
