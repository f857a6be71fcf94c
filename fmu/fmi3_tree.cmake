# Fills the FMI 3.0 tree TREE3 (its modelDescription.xml written by the generator) from the
# FMI 2.0 tree TREE2 of the same FMU: resources/, documentation/ and, for each
# "<2.0 directory>=<3.0 platform tuple>" of PLATFORMS (comma-separated), the binaries of
# binaries/<2.0 directory>/ that exist, as binaries/<3.0 platform tuple>/. The binaries are
# the same files: each exports the fmi2 and the fmi3 functions.
#   cmake -DTREE2=<dir> -DTREE3=<dir> -DPLATFORMS=linux64=x86_64-linux,... -P fmi3_tree.cmake
if(NOT TREE2 OR NOT TREE3 OR NOT PLATFORMS)
  message(FATAL_ERROR "fmi3_tree.cmake: -DTREE2, -DTREE3 and -DPLATFORMS are required")
endif()
if(NOT EXISTS ${TREE3}/modelDescription.xml)
  message(FATAL_ERROR "fmi3_tree.cmake: ${TREE3}/modelDescription.xml missing")
endif()
foreach(d resources documentation)
  file(REMOVE_RECURSE ${TREE3}/${d})
  if(IS_DIRECTORY ${TREE2}/${d})
    file(COPY ${TREE2}/${d} DESTINATION ${TREE3})
  endif()
endforeach()
file(REMOVE_RECURSE ${TREE3}/binaries)
string(REPLACE "," ";" pairs "${PLATFORMS}")
set(n 0)
foreach(pair ${pairs})
  string(REPLACE "=" ";" pair "${pair}")
  list(GET pair 0 from)
  list(GET pair 1 to)
  if(IS_DIRECTORY ${TREE2}/binaries/${from})
    file(MAKE_DIRECTORY ${TREE3}/binaries/${to})
    file(COPY ${TREE2}/binaries/${from}/ DESTINATION ${TREE3}/binaries/${to})
    math(EXPR n "${n} + 1")
  endif()
endforeach()
if(n EQUAL 0)
  message(FATAL_ERROR "fmi3_tree.cmake: ${TREE2} has no binaries of the platforms ${PLATFORMS}")
endif()
