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

# reliability.alloc's FMU (see the end of this file).
set(REL_ALLOC_TREE "")
if(NOT AUV_SYSTEM_DEPS AND TARGET REMUS100)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(REL_SYS_LIBXML2 IMPORTED_TARGET libxml-2.0)
  if(REL_SYS_LIBXML2_FOUND)
    set(REL_ALLOC_TREE ${CMAKE_BINARY_DIR}/fmu-shared-libxml2/REMUS100)
  else()
    message(STATUS "reliability.alloc: no libxml2-dev; it runs the shipped FMU, whose built-in "
                   "libxml2 it cannot tell from our code (install libxml2-dev)")
  endif()
endif()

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
  if(short STREQUAL "alloc" AND REL_ALLOC_TREE)
    add_test(NAME reliability.${short} COMMAND reltest_${short} ${REL_ALLOC_TREE})
  else()
    add_test(NAME reliability.${short} COMMAND reltest_${short})
  endif()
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
# allocation fails (test_alloc.c, part 3). While it does, the test reports itself skipped
# with those counts (an upstream defect this project cannot fix); it also reports skipped
# where malloc cannot be interposed (sanitizer builds).
if(TARGET reltest_alloc)
  add_test(NAME reliability.alloc_libxml2 COMMAND reltest_alloc --libxml2)
  set_tests_properties(reliability.alloc_libxml2 PROPERTIES SKIP_RETURN_CODE 77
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

# The shipped FMU carries libxml2 inside it, where a failed allocation cannot be told apart
# from one of our own code. reliability.alloc therefore runs a REMUS100 linked from the same
# objects with the system's shared libxml2 (same version, 2.9.14), whose frames the test
# recognises. Built only where the FMUs carry their own libxml2 and libxml2-dev is present.
if(REL_ALLOC_TREE)
  block()
    set(_tree ${REL_ALLOC_TREE})
    add_library(rel_REMUS100_shared_libxml2 SHARED $<TARGET_OBJECTS:auv_fmi_obj>
                ${CMAKE_BINARY_DIR}/fmu/gen/REMUS100/REMUS100_identity.c)
    target_include_directories(rel_REMUS100_shared_libxml2 PRIVATE ${CMAKE_SOURCE_DIR}/src/vehicle_fmu
                               ${CMAKE_SOURCE_DIR}/src/fmi)
    # Our static libraries as files, so that auv_coeffs' own libxml2 is not linked in.
    target_link_libraries(rel_REMUS100_shared_libxml2 PRIVATE
      $<TARGET_FILE:auv_fmi_common> $<TARGET_FILE:auv_sim> $<TARGET_FILE:auv_solver> $<TARGET_FILE:auv_coeffs>
      $<TARGET_FILE:auv_port>
      $<TARGET_FILE:auv_model> sundials_static PkgConfig::REL_SYS_LIBXML2 Threads::Threads m)
    add_dependencies(rel_REMUS100_shared_libxml2 auv_fmi_common auv_sim auv_solver auv_coeffs auv_port auv_model REMUS100_fmu)
    set_target_properties(rel_REMUS100_shared_libxml2 PROPERTIES PREFIX "" OUTPUT_NAME REMUS100
      C_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${_tree}/binaries/linux64)
    target_link_options(rel_REMUS100_shared_libxml2 PRIVATE
      -Wl,--version-script=${CMAKE_SOURCE_DIR}/fmu/fmi2.map -Wl,-z,defs)
    add_custom_command(TARGET rel_REMUS100_shared_libxml2 POST_BUILD
      COMMAND ${CMAKE_COMMAND} -E copy_if_different ${AUV_FMU_ROOT}/REMUS100/modelDescription.xml ${_tree}/
      COMMAND ${CMAKE_COMMAND} -E copy_directory ${AUV_FMU_ROOT}/REMUS100/resources ${_tree}/resources
      VERBATIM)
    add_dependencies(reltest_alloc rel_REMUS100_shared_libxml2)
    # The test tells libxml2's frames by their shared object: it links the same one, before
    # the static libxml2 that fmu_driver would bring.
    target_link_libraries(reltest_alloc PRIVATE PkgConfig::REL_SYS_LIBXML2)
  endblock()
endif()

# Label slow whatever takes seconds (failure injection at ~400 points, 1000 cycles and a 600 s
# manoeuvre), so that `ctest -LE slow` is the quick developer loop.
foreach(t reliability.alloc reliability.alloc_libxml2 reliability.cycles)
  if(TEST ${t})
    set_property(TEST ${t} APPEND PROPERTY LABELS slow)
  endif()
endforeach()
