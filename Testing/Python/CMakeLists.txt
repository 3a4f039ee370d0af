# Tests of the ParaView plugin through pvpython and pvbatch (Debian's
# python3-paraview and paraview), and of the installed tree.
find_program(ITAO_PVPYTHON pvpython REQUIRED)
find_program(ITAO_PVBATCH pvbatch REQUIRED)
# Debian's ParaView renders only through X: the screenshot tests run under Xvfb.
find_program(ITAO_XVFB_RUN xvfb-run REQUIRED)

set(plugin "$<TARGET_FILE:ITAO>")
set(data "${PROJECT_SOURCE_DIR}/Data")
set(out "${CMAKE_CURRENT_BINARY_DIR}/output")
set(common_env "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}")

# The C++ reference: the itao program on the same input and settings.
add_test(NAME ITAOPythonReference
  COMMAND itao "${data}/cup.obj" -o "${CMAKE_CURRENT_BINARY_DIR}/cup-reference.vtp"
    --subdivision 2 --resolution 128 -q)
set_tests_properties(ITAOPythonReference PROPERTIES
  FIXTURES_SETUP itao_python_reference LABELS "paraview;fast")

function(itao_paraview_test name interpreter script)
  add_test(NAME ${name}
    COMMAND ${interpreter} "${CMAKE_CURRENT_SOURCE_DIR}/${script}"
      --plugin "${plugin}" --data "${data}" --output "${out}/${name}" ${ARGN})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "${common_env}" LABELS "paraview;fast" TIMEOUT 300)
endfunction()

itao_paraview_test(TestPluginProxy ${ITAO_PVPYTHON} TestPluginProxy.py)
itao_paraview_test(TestPluginPipelinePvpython ${ITAO_PVPYTHON} TestPluginPipeline.py
  --reference "${CMAKE_CURRENT_BINARY_DIR}/cup-reference.vtp")
# pvbatch runs headless without X as long as nothing renders.
itao_paraview_test(TestPluginPipelinePvbatch ${ITAO_PVBATCH} TestPluginPipeline.py
  --reference "${CMAKE_CURRENT_BINARY_DIR}/cup-reference.vtp")
set_tests_properties(TestPluginPipelinePvpython TestPluginPipelinePvbatch PROPERTIES
  FIXTURES_REQUIRED itao_python_reference)
set(xvfb_pvpython "${ITAO_XVFB_RUN};-a;${ITAO_PVPYTHON}")
itao_paraview_test(TestPluginScreenshot "${xvfb_pvpython}" TestPluginScreenshot.py
  --baseline "${PROJECT_SOURCE_DIR}/Testing/Data/Baseline/TestPluginScreenshot.png")
