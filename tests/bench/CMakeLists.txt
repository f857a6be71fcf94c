# Benchmarks (issue 2's RHS cost, issue 7's FMU list). They are programs, not pass/fail
# tests: `cmake --build <dir> --target bench` builds and runs both with this build's paths
# (configure with -DCMAKE_BUILD_TYPE=Release for meaningful numbers). ctest only runs
# bench.smoke, both programs in --quick mode, to prove they run.
# `--target bench_callgrind` writes callgrind profiles of the FMU manoeuvre and idle steps.
if(NOT TARGET auv_model OR NOT TARGET auv_coeffs)
  return()
endif()

add_library(bench_common STATIC bench_common.c)
target_include_directories(bench_common PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_common PUBLIC auv_model m)

add_executable(bench_rhs bench_rhs.c)
target_link_libraries(bench_rhs PRIVATE bench_common auv_coeffs auv_model)
target_compile_definitions(bench_rhs PRIVATE AUV_RESOURCES_DIR="${CMAKE_SOURCE_DIR}/resources")

set(_bench_cmds COMMAND bench_rhs)
set(_smoke_solver "")

# bench_solver: CVODE configurations on the model directly (solver tuning evidence).
if(TARGET sundials_static)
  add_executable(bench_solver bench_solver.c fastops.c manoeuvre.c)
  target_link_libraries(bench_solver PRIVATE bench_common auv_sim auv_coeffs auv_model
                        sundials_static m)
  target_compile_definitions(bench_solver PRIVATE AUV_RESOURCES_DIR="${CMAKE_SOURCE_DIR}/resources")
  list(APPEND _bench_cmds COMMAND bench_solver)
  set(_smoke_solver $<TARGET_FILE:bench_solver>)
endif()
set(_smoke_fmu "")
if(TARGET fmus AND DEFINED AUV_FMU_ROOT AND TARGET REMUS100)
  add_executable(bench_fmu bench_fmu.c fmu_host.c manoeuvre.c)
  target_link_libraries(bench_fmu PRIVATE bench_common fmu_driver auv_sim auv_coeffs auv_model
                        auv_libxml2 ${CMAKE_DL_LIBS} m)
  target_compile_definitions(bench_fmu PRIVATE AUV_FMU_ROOT="${AUV_FMU_ROOT}")
  add_dependencies(bench_fmu fmus)
  list(APPEND _bench_cmds COMMAND bench_fmu --fmu ${AUV_FMU_ROOT}/REMUS100)
  set(_smoke_fmu $<TARGET_FILE:bench_fmu>)

  find_program(VALGRIND valgrind)
  find_program(CALLGRIND_ANNOTATE callgrind_annotate)
  if(VALGRIND AND CALLGRIND_ANNOTATE)
    set(_cg ${CMAKE_CURRENT_BINARY_DIR}/callgrind)
    add_custom_target(bench_callgrind
      COMMAND ${CMAKE_COMMAND} -E make_directory ${_cg}
      COMMAND ${VALGRIND} --tool=callgrind --callgrind-out-file=${_cg}/manoeuvre.out
              $<TARGET_FILE:bench_fmu> --fmu ${AUV_FMU_ROOT}/REMUS100 --profile manoeuvre
      COMMAND ${CALLGRIND_ANNOTATE} --inclusive=yes ${_cg}/manoeuvre.out > ${_cg}/manoeuvre_inclusive.txt
      COMMAND ${CALLGRIND_ANNOTATE} ${_cg}/manoeuvre.out > ${_cg}/manoeuvre_self.txt
      COMMAND ${VALGRIND} --tool=callgrind --callgrind-out-file=${_cg}/idle.out
              $<TARGET_FILE:bench_fmu> --fmu ${AUV_FMU_ROOT}/REMUS100 --profile idle
      COMMAND ${CALLGRIND_ANNOTATE} ${_cg}/idle.out > ${_cg}/idle_self.txt
      COMMAND ${CMAKE_COMMAND} -E echo "callgrind reports in ${_cg}/*.txt"
      DEPENDS bench_fmu
      USES_TERMINAL VERBATIM)
  endif()
endif()

add_custom_target(bench ${_bench_cmds} DEPENDS bench_rhs USES_TERMINAL VERBATIM)
foreach(t bench_fmu bench_solver)
  if(TARGET ${t})
    add_dependencies(bench ${t})
  endif()
endforeach()

add_test(NAME bench.smoke COMMAND ${CMAKE_COMMAND} -DRHS=$<TARGET_FILE:bench_rhs>
         -DSOLVER=${_smoke_solver} -DFMU=${_smoke_fmu} -DFMU_DIR=${AUV_FMU_ROOT}/REMUS100
         -P ${CMAKE_CURRENT_SOURCE_DIR}/smoke.cmake)
set_tests_properties(bench.smoke PROPERTIES TIMEOUT 120)
