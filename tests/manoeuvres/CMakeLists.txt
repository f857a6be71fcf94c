# Standard manoeuvres (ITTC-style) of the vehicle FMUs in closed loop with the Autopilot FMU,
# run by the harness (fmurun --system with the SSP systems of fmu/ssp), their figures
# (manoeuvre_figures), the validation against published figures, and the FMI cross-check
# artefacts.
#   ctest -R '^manoeuvre\.'            the manoeuvre tests (bands in scenarios/*.scn)
#   cmake --build build --target manoeuvres   CSV + PNG per manoeuvre in build/manoeuvres,
#                                      figures.md and validation.md (printed)
#   cmake --build build --target crosscheck   build/crosscheck/<manoeuvre>/fmus/2.0/cs/linux64/
#                                      auv_fmu/<version>/<Model>/ (FMI cross-check layout)
add_executable(manoeuvre_figures manoeuvre_figures.c mf_csv.c mf_figures.c mf_convert.c)
target_link_libraries(manoeuvre_figures PRIVATE m)
# one cross-check directory against the FMI cross-check rules (reads the FMU's description)
add_executable(crosscheck_check crosscheck_check.c)
target_link_libraries(crosscheck_check PRIVATE auv_libxml2 PkgConfig::MINIZIP m)

# the figures on synthetic runs whose figures are known in closed form
add_executable(test_mf_figures test_mf_figures.c mf_csv.c mf_figures.c
               ${CMAKE_SOURCE_DIR}/tests/unit/testcheck.c)
target_include_directories(test_mf_figures PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit)
target_link_libraries(test_mf_figures PRIVATE m)
add_test(NAME manoeuvre.figures_synthetic
  COMMAND test_mf_figures ${CMAKE_CURRENT_BINARY_DIR})

# the manoeuvre logic of the autopilot on its own (pure C, no FMI)
if(TARGET auv_autopilot)
  add_executable(test_manoeuvre_modes test_manoeuvre_modes.c
                 ${CMAKE_SOURCE_DIR}/tests/unit/testcheck.c)
  target_include_directories(test_manoeuvre_modes PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit)
  target_link_libraries(test_manoeuvre_modes PRIVATE auv_autopilot m)
  add_test(NAME manoeuvre.autopilot_modes COMMAND test_manoeuvre_modes)
endif()

if(NOT TARGET fmurun OR NOT TARGET ssp OR NOT TARGET REMUS100_fmu OR NOT TARGET NPSAUV2_fmu)
  message(STATUS "tests/manoeuvres: fmurun, the vehicle FMUs or the SSP systems missing; "
                 "manoeuvre runs not defined")
  return()
endif()

set(MNV_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(MNV_SCN ${MNV_DIR}/scenarios)
set(MNV_FMU_DIR ${CMAKE_BINARY_DIR}/fmu)
set(MNV_AP_RES ${CMAKE_SOURCE_DIR}/src/autopilot_fmu/resources)
set(MNV_TEST_OUT ${CMAKE_CURRENT_BINARY_DIR}/out)
find_program(MNV_GNUPLOT gnuplot)
set(MNV_PLOT_GP ${CMAKE_SOURCE_DIR}/src/fmurun/plot_run.gp)

# the ITTC manoeuvres (figures table, cross-check) and the validation runs
set(MNV_MANOEUVRES remus_turning remus_zigzag_h remus_zigzag_v remus_depth remus_survey
    remus_heading_current nps_turning nps_zigzag_h nps_zigzag_v)
set(MNV_VALIDATION remus_speed_1500 remus_sim_speed_1500 nps_speed_1500 nps_speed_1000)
set(MNV_MIRROR sym_turn_port sym_turn_stbd sym_zigzag_port sym_zigzag_stbd real_turn_port
    real_turn_stbd)

set(MNV_COMMON -DFMURUN=$<TARGET_FILE:fmurun> -DFIGTOOL=$<TARGET_FILE:manoeuvre_figures>
    -DFMU_DIR=${MNV_FMU_DIR} -DAP_RESOURCES=${MNV_AP_RES})

# ---- tests -----------------------------------------------------------------------------
foreach(name ${MNV_MANOEUVRES} ${MNV_VALIDATION} ${MNV_MIRROR})
  add_test(NAME manoeuvre.${name}
    COMMAND ${CMAKE_COMMAND} ${MNV_COMMON} -DSCENARIO=${MNV_SCN}/${name}.scn -DNAME=${name}
            -DOUT=${MNV_TEST_OUT} -DCHECK=ON -P ${MNV_DIR}/run_manoeuvre.cmake)
  set_tests_properties(manoeuvre.${name} PROPERTIES TIMEOUT 60)
endforeach()
foreach(name ${MNV_VALIDATION})
  set_tests_properties(manoeuvre.${name} PROPERTIES FIXTURES_SETUP mnv_validation)
endforeach()
# published figures vs ours, within the bands of validation.txt
add_test(NAME manoeuvre.validation
  COMMAND manoeuvre_figures validate ${MNV_DIR}/validation.txt ${MNV_TEST_OUT}
          ${MNV_TEST_OUT}/validation.md)
set_tests_properties(manoeuvre.validation PROPERTIES FIXTURES_REQUIRED mnv_validation)
# mirror pairs: the starboard run is the port run mirrored in the vertical x-z plane. The
# runs use CVODE rtol 1e-9; the mirrored runs agree to about 1e-8 (m, rad, m/s), so 1e-6
# leaves a factor 100 for other machines and compilers, while the real vehicle's propeller
# torque breaks the symmetry (mirror_turn_torque must find the difference).
foreach(pair "turn;sym_turn;1e-6" "zigzag;sym_zigzag;1e-6" "turn_torque;real_turn;1e-6")
  list(GET pair 0 what)
  list(GET pair 1 runs)
  list(GET pair 2 tol)
  set_tests_properties(manoeuvre.${runs}_port manoeuvre.${runs}_stbd PROPERTIES
                       FIXTURES_SETUP mnv_mirror_${what})
  add_test(NAME manoeuvre.mirror_${what}
    COMMAND manoeuvre_figures mirror ${MNV_TEST_OUT}/${runs}_port.csv
            ${MNV_TEST_OUT}/${runs}_stbd.csv ${tol})
  set_tests_properties(manoeuvre.mirror_${what} PROPERTIES FIXTURES_REQUIRED mnv_mirror_${what})
endforeach()
# the negative control passes when the comparison ran and found the heading asymmetric
set_tests_properties(manoeuvre.mirror_turn_torque PROPERTIES
                     PASS_REGULAR_EXPRESSION "mirror psi +max [|]difference[|] [^ ]+  > tolerance")
# the NPS AUV II system is read, checked against both FMUs and run by the harness
add_test(NAME manoeuvre.ssp_npsauv2
  COMMAND fmurun --system ${MNV_FMU_DIR}/NPSAUV2_autopilot.ssp --stop 1 --output
          ${MNV_TEST_OUT}/ssp_npsauv2.csv)

# the cross-check production of one manoeuvre (the survey: the vehicle in a current, set
# as a constant input), its files against the cross-check rules, the replay from them alone
add_test(NAME manoeuvre.crosscheck_remus_survey
  COMMAND ${CMAKE_COMMAND} ${MNV_COMMON} -DRUNNER=${MNV_DIR}/run_manoeuvre.cmake
          -DCHECKER=$<TARGET_FILE:crosscheck_check> -DTOOL_VERSION=${PROJECT_VERSION}
          -DSCENARIO=${MNV_SCN}/remus_survey.scn -DNAME=remus_survey
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/crosscheck_test -P ${MNV_DIR}/crosscheck_test.cmake)
# four 420 s runs: generous for the sanitizer build
set_tests_properties(manoeuvre.crosscheck_remus_survey PROPERTIES TIMEOUT 300)

# ---- targets ---------------------------------------------------------------------------
set(MNV_ALL_ARGS ${MNV_COMMON} -DRUNNER=${MNV_DIR}/run_manoeuvre.cmake -DSCN_DIR=${MNV_SCN}
    -DVALIDATION=${MNV_DIR}/validation.txt -DGNUPLOT=${MNV_GNUPLOT} -DPLOT_GP=${MNV_PLOT_GP}
    -DFIG_GP=${MNV_DIR}/manoeuvre_plot.gp)
# lists go to the script comma-separated
string(REPLACE ";" "," _mnv_list "${MNV_MANOEUVRES}")
string(REPLACE ";" "," _val_list "${MNV_VALIDATION}")
add_custom_target(manoeuvres
  COMMAND ${CMAKE_COMMAND} ${MNV_ALL_ARGS} -DOUT=${CMAKE_BINARY_DIR}/manoeuvres
          -DMANOEUVRES=${_mnv_list} -DVALIDATION_RUNS=${_val_list}
          -P ${MNV_DIR}/manoeuvres_all.cmake
  DEPENDS fmurun manoeuvre_figures ssp REMUS100_fmu NPSAUV2_fmu
  COMMENT "manoeuvres: running every manoeuvre into build/manoeuvres"
  VERBATIM)
add_custom_target(crosscheck
  COMMAND ${CMAKE_COMMAND} ${MNV_ALL_ARGS} -DOUT=${CMAKE_BINARY_DIR}/crosscheck/runs
          -DMANOEUVRES=${_mnv_list} -DCROSSCHECK=${CMAKE_BINARY_DIR}/crosscheck
          -DTOOL_VERSION=${PROJECT_VERSION} -DCHECKER=$<TARGET_FILE:crosscheck_check>
          -P ${MNV_DIR}/manoeuvres_all.cmake
  DEPENDS fmurun manoeuvre_figures crosscheck_check ssp REMUS100_fmu NPSAUV2_fmu
  COMMENT "crosscheck: FMI cross-check files into build/crosscheck"
  VERBATIM)

# ---- surface waves (issue 8; helper "waves") ------------------------------------------------
# REMUS 100 holding 2 m in sea state 3 vs calm water, and the e^(-kz) decay of the response to
# a small regular wave between 2 m and 6 m, checked by waves_compare against linear wave
# theory; `--target manoeuvre_waves` (also run by `manoeuvres`) plots depth and pitch of
# both runs on the same axes into build/manoeuvres/remus_waves.png.
add_executable(waves_compare waves_compare.c mf_csv.c ${CMAKE_SOURCE_DIR}/tests/unit/testcheck.c)
target_include_directories(waves_compare PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit)
target_link_libraries(waves_compare PRIVATE m)
set(MNV_WAVES remus_waves_calm remus_waves_ss3 remus_waves_regular_2m remus_waves_regular_6m)
foreach(name ${MNV_WAVES})
  add_test(NAME manoeuvre.${name}
    COMMAND ${CMAKE_COMMAND} ${MNV_COMMON} -DSCENARIO=${MNV_SCN}/${name}.scn -DNAME=${name}
            -DOUT=${MNV_TEST_OUT} -DCHECK=ON -P ${MNV_DIR}/run_manoeuvre.cmake)
  # 100 wave components per right-hand side: the 600 s sea takes 8 s (Release), 17 s (ASan)
  set_tests_properties(manoeuvre.${name} PROPERTIES TIMEOUT 120)
endforeach()
set_tests_properties(manoeuvre.remus_waves_calm manoeuvre.remus_waves_ss3 PROPERTIES
                     FIXTURES_SETUP mnv_waves_sea)
set_tests_properties(manoeuvre.remus_waves_regular_2m manoeuvre.remus_waves_regular_6m
                     PROPERTIES FIXTURES_SETUP mnv_waves_decay)
add_test(NAME manoeuvre.waves_sea
  COMMAND waves_compare sea ${MNV_TEST_OUT}/remus_waves_calm.csv ${MNV_SCN}/remus_waves_ss3.scn
          ${MNV_TEST_OUT}/remus_waves_ss3.csv)
set_tests_properties(manoeuvre.waves_sea PROPERTIES FIXTURES_REQUIRED mnv_waves_sea)
add_test(NAME manoeuvre.waves_decay
  COMMAND waves_compare decay ${MNV_SCN}/remus_waves_regular_2m.scn
          ${MNV_TEST_OUT}/remus_waves_regular_2m.csv ${MNV_TEST_OUT}/remus_waves_regular_6m.csv)
set_tests_properties(manoeuvre.waves_decay PROPERTIES FIXTURES_REQUIRED mnv_waves_decay)
add_custom_target(manoeuvre_waves
  COMMAND ${CMAKE_COMMAND} ${MNV_ALL_ARGS} -DOUT=${CMAKE_BINARY_DIR}/manoeuvres
          -DWAVES_TOOL=$<TARGET_FILE:waves_compare> -DWAVES_GP=${MNV_DIR}/waves_plot.gp
          -P ${MNV_DIR}/waves_all.cmake
  DEPENDS fmurun manoeuvre_figures waves_compare ssp REMUS100_fmu
  COMMENT "manoeuvre_waves: REMUS 100 at 2 m in sea state 3 vs calm -> build/manoeuvres/remus_waves.png"
  VERBATIM)
add_dependencies(manoeuvres manoeuvre_waves)

# Label slow the long runs (the cross-check production: four 420 s runs; the 600 s seas and
# the test that compares them), so that `ctest -LE slow` is the quick developer loop.
set_property(TEST manoeuvre.crosscheck_remus_survey manoeuvre.remus_waves_calm
             manoeuvre.remus_waves_ss3 manoeuvre.waves_sea APPEND PROPERTY LABELS slow)
