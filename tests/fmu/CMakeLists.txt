# FMU tests: each test_<name>.c is an executable run as ctest test fmu.<name> against the
# unpacked FMU trees in build/fmu/. The driver (fmu_driver.c) loads an FMU with dlopen the
# way a host does; tests that compare with the model itself also link the physics.
if(NOT TARGET fmus OR NOT DEFINED AUV_FMU_ROOT)
  return()
endif()

add_library(fmu_driver STATIC fmu_driver.c)
target_include_directories(fmu_driver PUBLIC ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}
                           ${CMAKE_SOURCE_DIR}/tests/unit)
target_link_libraries(fmu_driver PUBLIC auv_libxml2 ${CMAKE_DL_LIBS} m)

find_package(Threads REQUIRED)
file(GLOB AUV_FMU_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
foreach(src ${AUV_FMU_TESTS})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^test_" "" short ${name})
  add_executable(fmutest_${short} ${src} ${CMAKE_SOURCE_DIR}/tests/unit/testutil.c ${CMAKE_SOURCE_DIR}/tests/unit/testcheck.c)
  target_link_libraries(fmutest_${short} PRIVATE fmu_driver auv_fmi_common auv_sim auv_solver auv_coeffs
                        auv_model Threads::Threads PkgConfig::MINIZIP)
  target_compile_definitions(fmutest_${short} PRIVATE
    AUV_FMU_ROOT="${AUV_FMU_ROOT}" AUV_RESOURCES_DIR="${CMAKE_SOURCE_DIR}/resources"
    AUV_SOURCE_DIR="${CMAKE_SOURCE_DIR}" AUV_WIN64_FMUS=$<BOOL:${AUV_WIN64}>)
  add_dependencies(fmutest_${short} fmus)
  if(short STREQUAL "init_deps")
    continue() # one test per FMU and FMI version, below
  endif()
  add_test(NAME fmu.${short} COMMAND fmutest_${short})
  set_tests_properties(fmu.${short} PROPERTIES TIMEOUT 120)
endforeach()

# fmu.init_deps_<ID>_fmi<2|3>: the InitialUnknowns' dependencies of each description against
# the binary, through that version's entry points (NPSAUV2's, with its ~190 knowns, take
# about 5 s each and are labelled slow).
if(TARGET fmutest_init_deps)
  if(TARGET Autopilot_fmu3)
    add_dependencies(fmutest_init_deps Autopilot_fmu3)
  endif()
  foreach(_id REMUS100 NPSAUV2 Autopilot)
    foreach(_v 2 3)
      add_test(NAME fmu.init_deps_${_id}_fmi${_v} COMMAND fmutest_init_deps ${_id} ${_v})
      set(_labels "fmu")
      if(_id STREQUAL "NPSAUV2")
        set(_labels "fmu;slow")
      endif()
      set_tests_properties(fmu.init_deps_${_id}_fmi${_v} PROPERTIES TIMEOUT 120
                           LABELS "${_labels}")
    endforeach()
  endforeach()
endif()

# test_varlist links the variable-list machinery itself (no FMU needed for it).
if(TARGET fmutest_varlist)
  target_sources(fmutest_varlist PRIVATE ${CMAKE_SOURCE_DIR}/src/vehicle_fmu/fmu_vars.c)
  target_include_directories(fmutest_varlist PRIVATE ${CMAKE_SOURCE_DIR}/src/vehicle_fmu)
  target_link_libraries(fmutest_varlist PRIVATE auv_fmi_mdgen)
endif()

add_test(NAME fmu.elf COMMAND ${CMAKE_COMMAND} -DROOT=${AUV_FMU_ROOT} -DSANITIZE=${AUV_SANITIZE}
         -DPORTABLE=${AUV_FMUS_PORTABLE}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_elf.cmake)
# fmu.pe: the same for each win64 DLL (exports, and imports only Windows system DLLs).
find_program(AUV_MINGW_OBJDUMP x86_64-w64-mingw32-objdump)
add_test(NAME fmu.pe COMMAND ${CMAKE_COMMAND} -DROOT=${AUV_FMU_ROOT} -DOBJDUMP=${AUV_MINGW_OBJDUMP}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_pe.cmake)
set_tests_properties(fmu.pe PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP: ")

# GUID: deterministic for the same inputs, different when the build flags or the set differ.
add_test(NAME fmu.guid COMMAND ${CMAKE_COMMAND} -DMDGEN=$<TARGET_FILE:mdgen>
         -DSRC=${CMAKE_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/guid_test
         -P ${CMAKE_CURRENT_SOURCE_DIR}/check_guid.cmake)

# fmu.fmi3 also compares the Autopilot's two versions
if(TARGET fmutest_fmi3 AND TARGET Autopilot_fmu3)
  add_dependencies(fmutest_fmi3 Autopilot_fmu3)
endif()

# fmu.md3_schema_<ID>: every FMI 3.0 modelDescription against the project's FMI 3.0 schema
# (fmu/schema/fmi3ModelDescription.xsd) with xmllint; REMUS100's broken copies
# (fmu/schema/md3_mutations.txt) must be refused.
find_program(AUV_XMLLINT_MD3 xmllint)
if(AUV_XMLLINT_MD3)
  foreach(_id REMUS100 NPSAUV2 Autopilot)
    set(_md3_args "")
    if(_id STREQUAL "REMUS100")
      set(_md3_args -DMUTATE=ON -DCASES=${CMAKE_SOURCE_DIR}/fmu/schema/md3_mutations.txt)
    endif()
    add_test(NAME fmu.md3_schema_${_id}
      COMMAND ${CMAKE_COMMAND} -DXMLLINT=${AUV_XMLLINT_MD3}
              -DSCHEMA=${CMAKE_SOURCE_DIR}/fmu/schema/fmi3ModelDescription.xsd
              -DFILE=${AUV_FMU_ROOT}/${_id}-fmi3/modelDescription.xml
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/md3_schema/${_id} ${_md3_args}
              -P ${CMAKE_SOURCE_DIR}/fmu/ssp/schema_check.cmake)
  endforeach()
else()
  message(WARNING "xmllint (libxml2-utils) not found: the fmu.md3_schema_* tests are not defined")
endif()

# Exact FMU states need a build with CVODE's internals (src/solver/CMakeLists.txt); the test
# says why it skips otherwise.
set_tests_properties(fmu.exact_state PROPERTIES SKIP_RETURN_CODE 77 LABELS "fmu;state")

# The same under valgrind memcheck (the snapshot copies CVODE's memory: no read of an
# uninitialised or freed byte, no leak).
find_program(AUV_VALGRIND valgrind)
if(AUV_VALGRIND AND TARGET fmutest_exact_state AND NOT AUV_SANITIZE)
  add_test(NAME fmu.valgrind_exact_state
           COMMAND ${AUV_VALGRIND} --error-exitcode=1 --leak-check=full
                   --errors-for-leak-kinds=definite,indirect --track-origins=yes
                   $<TARGET_FILE:fmutest_exact_state>)
  set_tests_properties(fmu.valgrind_exact_state PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900
                       LABELS "fmu;state;valgrind;slow")
endif()
