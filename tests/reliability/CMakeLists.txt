# Reliability tests: each test_<name>.c is an executable run as ctest test reliability.<name>
# against the unpacked FMU trees in build/fmu/, through the host-side driver of tests/fmu.
#   cycles        1000 instantiate/initialise/step/free cycles and a 600 s manoeuvre
#   wrong_state   every fmi2 function in every state where the standard forbids it
#   nonfinite     NaN/Inf on every Real input and parameter (coefficients included)
#   clamp         out-of-range fin and propeller commands: clamped, one log line
#   discard       CVODE failure from an absurd coefficient: fmi2Discard and recovery
#   alloc         allocation failure (host allocateMemory, and malloc itself); alloc_libxml2:
#                 libxml2's own out-of-memory defects (expected to fail)
#   callbacks     NULL logger / environment / instance name
#   quiet         nothing on the host's stdout/stderr, whatever fails (libxml2 included)
#   replay_*      call sequences of fmusim, FMPy, OMSimulator, libcosim, Simulink
# plus reliability.valgrind_cycles (memcheck over the whole cycles test) when valgrind is
# installed.
if(NOT TARGET fmu_driver OR NOT DEFINED AUV_FMU_ROOT)
  return()
endif()

add_library(rel_util STATIC rel_util.c)
target_link_libraries(rel_util PUBLIC fmu_driver)
target_compile_definitions(rel_util PUBLIC AUV_FMU_ROOT="${AUV_FMU_ROOT}")

file(GLOB AUV_REL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${AUV_REL_TESTS})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^test_" "" short ${name})
  add_executable(reltest_${short} ${src} ${CMAKE_SOURCE_DIR}/tests/unit/testutil.c ${CMAKE_SOURCE_DIR}/tests/unit/testcheck.c)
  target_link_libraries(reltest_${short} PRIVATE rel_util fmu_driver auv_model m)
  target_compile_definitions(reltest_${short} PRIVATE
    AUV_RESOURCES_DIR="${CMAKE_SOURCE_DIR}/resources" AUV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(reltest_${short} fmus)
  if(TARGET Autopilot_fmu)
    add_dependencies(reltest_${short} Autopilot_fmu)
  endif()
  add_test(NAME reliability.${short} COMMAND reltest_${short})
  set_tests_properties(reliability.${short} PROPERTIES TIMEOUT 300 LABELS reliability)
endforeach()

# libcosim's worker threads
if(TARGET reltest_replay_libcosim)
  find_package(Threads REQUIRED)
  target_link_libraries(reltest_replay_libcosim PRIVATE Threads::Threads)
endif()

# malloc interposition (failing the k-th allocation inside the FMU) cannot coexist with
# AddressSanitizer's own allocator, nor with valgrind's; only in plain builds.
if(TARGET reltest_alloc AND NOT AUV_SANITIZE)
  target_compile_definitions(reltest_alloc PRIVATE REL_INTERPOSE_MALLOC=1)
endif()
# libxml2's own out-of-memory defects, with nothing of ours in between: libxml2 2.9.14 leaks
# in xmlParserInputBufferCreateMem and xmlRegexpCompile and crashes in xmlSchemaParse when an
# allocation fails (test_alloc.c, part 3), so this test is expected to fail; it reports
# "skipped" where malloc cannot be interposed (sanitizer builds).
if(TARGET reltest_alloc)
  add_test(NAME reliability.alloc_libxml2 COMMAND reltest_alloc --libxml2)
  set_tests_properties(reliability.alloc_libxml2 PROPERTIES WILL_FAIL TRUE SKIP_RETURN_CODE 77
                       TIMEOUT 300 LABELS reliability)
endif()

# valgrind memcheck over the full cycle test: 1000 cycles and the 600 s manoeuvre (measured
# 306 s on 2 busy cores; the longest test of the suite, so it is started first).
find_program(AUV_VALGRIND valgrind)
if(AUV_VALGRIND AND TARGET reltest_cycles AND NOT AUV_SANITIZE)
  add_test(NAME reliability.valgrind_cycles
           COMMAND ${AUV_VALGRIND} --error-exitcode=1 --leak-check=full
                   --errors-for-leak-kinds=definite,indirect --track-origins=yes
                   $<TARGET_FILE:reltest_cycles> 1000 600)
  set_tests_properties(reliability.valgrind_cycles PROPERTIES TIMEOUT 1800 COST 1000
                       LABELS "reliability;valgrind;slow")
endif()

# Label slow whatever takes seconds (failure injection at ~400 points, 1000 cycles and a 600 s
# manoeuvre), so that `ctest -LE slow` is the quick developer loop.
foreach(t reliability.alloc reliability.alloc_libxml2 reliability.cycles)
  if(TEST ${t})
    set_property(TEST ${t} APPEND PROPERTY LABELS slow)
  endif()
endforeach()
