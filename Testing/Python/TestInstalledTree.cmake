# SPDX-License-Identifier: BSD-3-Clause
# cmake -DBUILD_DIR=... -DPREFIX=... -DSOURCE_DIR=... -DWORK_DIR=... -DVTK_DIR=...
#       -DGENERATOR=... -DCXX_COMPILER=... -P TestInstalledTree.cmake
#
# Installs the build tree into PREFIX with `cmake --install`, checks what it
# holds, then configures, builds and runs Documentation/examples/cxx against it
# (find_package(VTK) + find_package(ITAO)) and the installed itao program.
cmake_minimum_required(VERSION 3.16)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if (NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif ()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE "${PREFIX}" "${WORK_DIR}")
run("${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}")

foreach (f
    bin/itao
    lib/libITAOFilters.so
    include/ITAO/vtkInformationAmbientOcclusion.h
    include/ITAO/ITAOFiltersModule.h
    lib/cmake/ITAO/ITAOConfig.cmake
    lib/cmake/ITAO/ITAOConfigVersion.cmake
    lib/cmake/ITAO/ITAO-targets.cmake
    lib/paraview-5.11/plugins/ITAO/ITAO.so)
  if (NOT EXISTS "${PREFIX}/${f}")
    message(FATAL_ERROR "not installed: ${f}")
  endif ()
  message(STATUS "installed ${f}")
endforeach ()
# The module links the static core libraries privately: nothing of them is installed.
file(GLOB_RECURSE core_files "${PREFIX}/*ITAOCore*" "${PREFIX}/*ITAOBase*"
  "${PREFIX}/*ITAOVisibility*" "${PREFIX}/*ITAOChannel*" "${PREFIX}/*ITAOEngine*")
if (core_files)
  message(FATAL_ERROR "the private core leaked into the install: ${core_files}")
endif ()

run("${CMAKE_COMMAND}" -S "${SOURCE_DIR}/Documentation/examples/cxx" -B "${WORK_DIR}"
  -G "${GENERATOR}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" -DCMAKE_BUILD_TYPE=Release
  "-DCMAKE_PREFIX_PATH=${PREFIX}" "-DVTK_DIR=${VTK_DIR}")
run("${CMAKE_COMMAND}" --build "${WORK_DIR}")

set(mesh "${SOURCE_DIR}/Data/cup.obj")
run("${WORK_DIR}/itao_example" "${mesh}" "${WORK_DIR}/cup-example.vtp" 2 128)
message(STATUS "itao_example: ${run_output}")
if (NOT run_output MATCHES "^6144 cells, 162 viewpoints, I\\(V,O\\) = ([0-9.]+) bits")
  message(FATAL_ERROR "unexpected output of itao_example: ${run_output}")
endif ()
set(example_mi "${CMAKE_MATCH_1}")
if (NOT EXISTS "${WORK_DIR}/cup-example.vtp")
  message(FATAL_ERROR "itao_example wrote no cup-example.vtp")
endif ()

# The installed itao (its RUNPATH finds the installed library) on the same input.
run("${PREFIX}/bin/itao" "${mesh}" -o "${WORK_DIR}/cup-itao.vtp" --subdivision 2 --resolution 128)
message(STATUS "installed itao: ${run_output}")
if (NOT run_output MATCHES "I\\(V,O\\) = ([0-9.]+) bits")
  message(FATAL_ERROR "unexpected output of the installed itao: ${run_output}")
endif ()
set(itao_mi "${CMAKE_MATCH_1}")
# itao prints 6 decimals, the example 12 significant digits: the example's,
# cut to 6 decimals, is itao's up to the last digit's rounding.
string(REGEX MATCH "^[0-9]+\\.[0-9][0-9][0-9][0-9][0-9]" a "${example_mi}")
string(REGEX MATCH "^[0-9]+\\.[0-9][0-9][0-9][0-9][0-9]" b "${itao_mi}")
if (NOT a STREQUAL b OR a STREQUAL "")
  message(FATAL_ERROR "I(V,O): example ${example_mi}, installed itao ${itao_mi}")
endif ()
message(STATUS "ok I(V,O) of the example ${example_mi}, of the installed itao ${itao_mi}")
