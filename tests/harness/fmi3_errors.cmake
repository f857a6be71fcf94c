# harness.fmi3_errors: fmurun refuses broken FMI 3.0 FMUs with a clear message and the exit
# code it gives the same fault in an FMI 2.0 FMU (3: the FMU was rejected; 1: the FMU failed).
# Each case is a copy of the REMUS100 FMI 3.0 folder with one thing broken; where FMI 2.0 has
# the same fault, the REMUS100 FMI 2.0 folder broken alike gives the expected exit code. Also:
# <Alias> names read and set their variables, an alias with a display unit its unit lacks is
# refused.
#   cmake -DFMURUN=... -DTREE2=<build>/fmu/REMUS100 -DTREE3=<build>/fmu/REMUS100-fmi3
#         -DFMI2_ONLY_SO=<a shared object that exports only fmi2 functions> -DWORK=dir -P fmi3_errors.cmake
foreach(v FMURUN TREE2 TREE3 FMI2_ONLY_SO WORK)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "fmi3_errors.cmake: -D${v}=... missing")
  endif()
endforeach()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(failures "")

# copy(NAME VERSION): WORK/NAME, a copy of the FMI VERSION tree; its description in md_<NAME>
macro(copy name version)
  file(COPY ${TREE${version}}/ DESTINATION ${WORK}/${name})
  file(READ ${WORK}/${name}/modelDescription.xml md_${name})
endmacro()

# edit(NAME FROM TO): replaces FROM by TO in NAME's description, which must contain it
function(edit name from to)
  string(FIND "${md_${name}}" "${from}" at)
  if(at LESS 0)
    message(FATAL_ERROR "${name}: '${from}' is not in the description")
  endif()
  string(REPLACE "${from}" "${to}" md "${md_${name}}")
  file(WRITE ${WORK}/${name}/modelDescription.xml "${md}")
endfunction()

# expect(NAME CODE REGEX [fmurun options]): fmurun on WORK/NAME exits with CODE, saying REGEX
function(expect name code regex)
  execute_process(COMMAND ${FMURUN} --stop 1 --step 0.5 ${ARGN} --output ${WORK}/${name}.csv ${WORK}/${name}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL code OR NOT out MATCHES "${regex}")
    set(failures "${failures}\n${name}: expected exit ${code} and '${regex}', got ${rc}:\n${out}" PARENT_SCOPE)
  else()
    message(STATUS "${name}: exit ${rc}, ${CMAKE_MATCH_0}")
  endif()
endfunction()

# a version fmurun does not run
copy(version3 3)
edit(version3 "fmiVersion=\"3.0\"" "fmiVersion=\"4.0\"")
expect(version3 3 "fmiVersion is \"4.0\"; fmurun runs FMI 2.0 \\(fmiVersion=\"2.0\"\\) and FMI 3.0")
copy(version2 2)
edit(version2 "fmiVersion=\"2.0\"" "fmiVersion=\"4.0\"")
expect(version2 3 "fmiVersion is \"4.0\"")

# no binary for this platform: FMI 3.0 looks in x86_64-linux only, not in FMI 2.0's linux64
copy(nobinary3 3)
file(RENAME ${WORK}/nobinary3/binaries/x86_64-linux ${WORK}/nobinary3/binaries/linux64)
expect(nobinary3 3 "the FMU has no binary for this platform, binaries/x86_64-linux/REMUS100.so \\(it has binaries for:[^)]*linux64")
copy(nobinary2 2)
file(REMOVE_RECURSE ${WORK}/nobinary2/binaries/linux64)
expect(nobinary2 3 "the FMU has no binary for this platform, binaries/linux64/REMUS100.so")

# a binary without the fmi3 functions (an FMI 2.0 one)
copy(nosymbol3 3)
file(REMOVE ${WORK}/nosymbol3/binaries/x86_64-linux/REMUS100.so)
configure_file(${FMI2_ONLY_SO} ${WORK}/nosymbol3/binaries/x86_64-linux/REMUS100.so COPYONLY)
expect(nosymbol3 3 "binaries/x86_64-linux/REMUS100.so does not export fmi3GetVersion \\(required for every FMU\\)")

# the instantiationToken: another build's is refused by the FMU, a missing one by fmurun
copy(token3 3)
string(REGEX REPLACE "instantiationToken=\"[^\"]*\"" "instantiationToken=\"{00000000-0000-0000-0000-000000000000}\""
       md "${md_token3}")
file(WRITE ${WORK}/token3/modelDescription.xml "${md}")
expect(token3 1 "GUID mismatch.*fmi3InstantiateCoSimulation\\(\"REMUS100\"\\) failed \\(returned NULL\\)")
file(RENAME ${WORK}/token3 ${WORK}/token3me)
expect(token3me 1 "fmi3InstantiateModelExchange\\(\"REMUS100\"\\) failed \\(returned NULL\\)" --me)
copy(token2 2)
string(REGEX REPLACE "guid=\"[^\"]*\"" "guid=\"{00000000-0000-0000-0000-000000000000}\"" md "${md_token2}")
file(WRITE ${WORK}/token2/modelDescription.xml "${md}")
expect(token2 1 "fmi2Instantiate\\(\"REMUS100\"\\) failed \\(returned NULL\\)")
copy(notoken3 3)
string(REGEX REPLACE "instantiationToken=\"[^\"]*\"" "" md "${md_notoken3}")
file(WRITE ${WORK}/notoken3/modelDescription.xml "${md}")
expect(notoken3 3 "modelDescription.xml:[0-9]+: <fmiModelDescription> has no instantiationToken attribute")

# what fmurun does not run of FMI 3.0: other types, arrays, structural parameters
copy(type3 3)
edit(type3 "<Int32 name=\"wave_components\"" "<UInt64 name=\"wave_components\"")
expect(type3 3 "variable \"wave_components\" is a <UInt64>: fmurun runs FMI 3.0 FMUs with Float64, Int32, Boolean and String")
copy(array3 3)
string(REGEX REPLACE "(<Float64 name=\"z0\"[^>]*)/>" "\\1><Dimension start=\"1\"/></Float64>" md "${md_array3}")
file(WRITE ${WORK}/array3/modelDescription.xml "${md}")
expect(array3 3 "variable \"z0\" is an array \\(<Dimension>\\): fmurun runs scalar variables only")
copy(structural3 3)
string(REGEX REPLACE "(<Int32 name=\"wave_components\"[^>]*)causality=\"parameter\"" "\\1causality=\"structuralParameter\""
       md "${md_structural3}")
file(WRITE ${WORK}/structural3/modelDescription.xml "${md}")
expect(structural3 3 "variable \"wave_components\" is a structural parameter")

# an interface the FMU lacks: as in FMI 2.0, --me needs <ModelExchange>
copy(nome3 3)
string(REGEX REPLACE "<ModelExchange[^>]*/>" "" md "${md_nome3}")
file(WRITE ${WORK}/nome3/modelDescription.xml "${md}")
expect(nome3 2 "the FMU has no Model Exchange interface \\(no <ModelExchange>\\)" --me)

# an <Alias> is another name of the same value: it reads as the variable, a parameter's alias
# sets the parameter (with its own display unit), a display unit the unit lacks is refused
copy(alias3 3)
string(REGEX REPLACE "(<Float64 name=\"x\"[^>]*)/>" "\\1><Alias name=\"north\"/></Float64>" md "${md_alias3}")
string(REGEX REPLACE "(<Float64 name=\"U\"[^>]*)/>" "\\1><Alias name=\"speed\" displayUnit=\"kn\"/></Float64>"
       md "${md}")
string(REGEX REPLACE "(<Float64 name=\"trim_speed\"[^>]*)/>" "\\1><Alias name=\"cruise\" displayUnit=\"kn\"/></Float64>"
       md "${md}")
file(WRITE ${WORK}/alias3/modelDescription.xml "${md}")
foreach(f alias3 direct)
  if(f STREQUAL "alias3")
    set(a --set cruise=3kn --output-vars x,north,U,speed ${WORK}/alias3)
  else()
    set(a --set trim_speed=3kn --output-vars x,U ${TREE3})
  endif()
  execute_process(COMMAND ${FMURUN} --stop 5 --step 0.5 ${a} --output ${WORK}/${f}.csv
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    set(failures "${failures}\n${f}: exit ${rc}:\n${out}")
  endif()
endforeach()
file(STRINGS ${WORK}/alias3.csv with_alias)
file(STRINGS ${WORK}/direct.csv direct)
list(POP_FRONT with_alias header)
list(POP_FRONT direct)
set(without "")
foreach(row ${direct}) # time,x,U -> time,x,x,U,U
  string(REGEX REPLACE "^([^,]*),([^,]*),([^,]*)$" "\\1,\\2,\\2,\\3,\\3" row "${row}")
  list(APPEND without "${row}")
endforeach()
list(LENGTH with_alias rows)
if(NOT header STREQUAL "time,x,north,U,speed" OR NOT with_alias STREQUAL without OR NOT rows EQUAL 11)
  set(failures "${failures}\nalias3: the aliases do not read and set their variables (${header}, ${rows} rows)")
else()
  message(STATUS "alias3: north = x, speed = U, cruise=3kn sets trim_speed")
endif()
copy(badalias3 3)
string(REGEX REPLACE "(<Float64 name=\"x\"[^>]*)/>" "\\1><Alias name=\"north\" displayUnit=\"km\"/></Float64>" md
       "${md_badalias3}")
file(WRITE ${WORK}/badalias3/modelDescription.xml "${md}")
expect(badalias3 3 "alias \"north\": displayUnit \"km\" is not defined for unit \"m\"")

if(failures)
  message(FATAL_ERROR "${failures}")
endif()
