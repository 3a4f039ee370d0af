# Configures and builds ITAO with ITAO_BUILD_PLUGIN=OFF (the VTK module alone,
# found through find_package(VTK)), then runs that build's itao on Data/cup.obj
# and checks its summary line.
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(
  COMMAND "${CMAKE_COMMAND}" -S "${SOURCE_DIR}" -B "${WORK_DIR}" -G "${GENERATOR}"
    "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" -DCMAKE_BUILD_TYPE=Release
    -DITAO_BUILD_PLUGIN=OFF -DITAO_BUILD_TESTING=OFF "-DVTK_DIR=${VTK_DIR}"
  RESULT_VARIABLE rc)
if (NOT rc EQUAL 0)
  message(FATAL_ERROR "standalone configure failed (${rc})")
endif ()
execute_process(COMMAND "${CMAKE_COMMAND}" --build "${WORK_DIR}" RESULT_VARIABLE rc)
if (NOT rc EQUAL 0)
  message(FATAL_ERROR "standalone build failed (${rc})")
endif ()
if (EXISTS "${WORK_DIR}/lib/paraview-5.11")
  message(FATAL_ERROR "ITAO_BUILD_PLUGIN=OFF built a ParaView plugin")
endif ()
execute_process(
  COMMAND "${WORK_DIR}/bin/itao" "${DATA}/cup.obj" -o "${WORK_DIR}/cup.vtp"
    --subdivision 1 --resolution 64
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if (NOT rc EQUAL 0 OR NOT out MATCHES "itao: 6144 cells, 42 views" OR NOT EXISTS "${WORK_DIR}/cup.vtp")
  message(FATAL_ERROR "standalone itao: rc=${rc}\n${out}\n${err}")
endif ()
message(STATUS "standalone build ok: ${out}")
