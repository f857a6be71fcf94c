# Fuzz targets for every parser a host or a user can feed (issue 6): the coefficient-set
# loader, the FMU-state deserializer, and the harness's zip, modelDescription and input-CSV
# readers. Each fuzz_<target>.c defines LLVMFuzzerTestOneInput.
#
#  - Every build: fuzz_replay_<target> (the same entry point + replay_main.c, no libFuzzer)
#    and the ctest fuzz.replay_<target>, which runs the seed corpus corpus/<target>/ and
#    the regression inputs regressions/<target>/ (so each build re-checks past findings).
#  - -DAUV_FUZZ=ON with clang (CC=clang-14): the libFuzzer binaries <build>/fuzz/fuzz_<target>,
#    with the libraries they reach instrumented. Build them with `--target fuzz` only (the
#    instrumented libraries do not link into the FMU shared objects). run_fuzz.sh does all
#    of that.
option(AUV_FUZZ "Build the libFuzzer targets (clang only)" OFF)

set(AUV_FUZZ_TARGETS)
if(TARGET auv_coeffs)
  list(APPEND AUV_FUZZ_TARGETS coeffset)
endif()
if(TARGET fmurun_lib)
  list(APPEND AUV_FUZZ_TARGETS zip md csv)
endif()
if(TARGET auv_fmi_obj AND TARGET auv_solver)
  list(APPEND AUV_FUZZ_TARGETS fmustate)
endif()

# fuzz_target_deps(TARGET NAME): what the entry point of NAME links and needs to know.
function(fuzz_target_deps tgt name)
  target_include_directories(${tgt} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/src)
  target_compile_definitions(${tgt} PRIVATE AUV_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    AUV_RESOURCES_DIR="${CMAKE_SOURCE_DIR}/resources")
  if(name STREQUAL "coeffset")
    target_link_libraries(${tgt} PRIVATE auv_coeffs auv_model m)
  elseif(name STREQUAL "fmustate")
    # The vehicle FMU's own objects with a fixed identity, linked in (no dlopen), so the
    # fuzzer sees the deserializer's coverage.
    target_sources(${tgt} PRIVATE $<TARGET_OBJECTS:auv_fmi_obj> ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_identity.c)
    target_include_directories(${tgt} PRIVATE ${CMAKE_SOURCE_DIR}/src/vehicle_fmu)
    target_link_libraries(${tgt} PRIVATE auv_fmi_common auv_sim auv_solver auv_coeffs auv_model
      sundials_static auv_libxml2 m)
  else()
    target_link_libraries(${tgt} PRIVATE fmurun_lib)
  endif()
endfunction()

if(AUV_FUZZ)
  if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "AUV_FUZZ needs clang (configure with CC=clang-14), not ${CMAKE_C_COMPILER_ID}")
  endif()
  set(AUV_SAN_CFLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
      -fno-omit-frame-pointer -g)
  set(AUV_FUZZ_CFLAGS -fsanitize=fuzzer-no-link ${AUV_SAN_CFLAGS})
  # Coverage and sanitizers in the parsers under test, not only in the entry points.
  foreach(lib auv_coeffs fmurun_lib auv_fmi_obj auv_fmi_common)
    if(TARGET ${lib})
      target_compile_options(${lib} PRIVATE ${AUV_FUZZ_CFLAGS})
      target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
    endif()
  endforeach()
  # The physics and the solver only run what a parser accepted: sanitizers, no coverage.
  # Their numeric branches would give the fuzzer thousands of features that say nothing
  # about the input format, and the instrumentation made fuzz_fmustate 3x slower.
  foreach(lib auv_model auv_solver)
    if(TARGET ${lib})
      target_compile_options(${lib} PRIVATE ${AUV_SAN_CFLAGS})
      target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
    endif()
  endforeach()
  add_custom_target(fuzz)
  foreach(t ${AUV_FUZZ_TARGETS})
    add_executable(fuzz_${t} fuzz_${t}.c fuzz_common.c)
    fuzz_target_deps(fuzz_${t} ${t})
    target_compile_options(fuzz_${t} PRIVATE ${AUV_FUZZ_CFLAGS})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
    set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
    add_dependencies(fuzz fuzz_${t})
  endforeach()
else()
  foreach(t ${AUV_FUZZ_TARGETS})
    add_executable(fuzz_replay_${t} fuzz_${t}.c fuzz_common.c replay_main.c)
    fuzz_target_deps(fuzz_replay_${t} ${t})
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
    endif()
    add_test(NAME fuzz.replay_${t} COMMAND fuzz_replay_${t} ${inputs})
  endforeach()
  if(csv IN_LIST AUV_FUZZ_TARGETS)
    # exact values behind the csv regressions (the replay only shows they do not crash)
    add_executable(fuzz_test_csv_units test_csv_units.c fuzz_common.c
                   ${CMAKE_SOURCE_DIR}/tests/unit/testcheck.c)
    target_include_directories(fuzz_test_csv_units PRIVATE ${CMAKE_SOURCE_DIR}/tests/unit)
    fuzz_target_deps(fuzz_test_csv_units csv)
    add_test(NAME fuzz.csv_units COMMAND fuzz_test_csv_units)
  endif()
  if(fmustate IN_LIST AUV_FUZZ_TARGETS)
    # writes corpus/fmustate/ (run by hand when the state format changes; see the source)
    add_executable(fuzz_fmustate_seeds gen_fmustate_seeds.c)
    fuzz_target_deps(fuzz_fmustate_seeds fmustate)
  endif()
endif()
