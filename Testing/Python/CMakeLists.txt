# Tests of the ParaView plugin through pvpython and pvbatch (Debian's
# python3-paraview and paraview), and of the installed tree.
find_program(ITAO_PVPYTHON pvpython REQUIRED)
find_program(ITAO_PVBATCH pvbatch REQUIRED)
# Debian's ParaView renders only through X: the screenshot tests run under an
# Xvfb of their own (run_under_xvfb.sh; xauth makes its cookie).
find_program(ITAO_XVFB Xvfb REQUIRED)
find_program(ITAO_XAUTH xauth REQUIRED)

set(plugin "$<TARGET_FILE:ITAO>")
set(data "${PROJECT_SOURCE_DIR}/Data")
set(out "${CMAKE_CURRENT_BINARY_DIR}/output")
set(common_env "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}")

# The C++ reference: the itao program on the same input and settings.
add_test(NAME ITAOPythonReference
  COMMAND itao "${data}/cup.obj" -o "${CMAKE_CURRENT_BINARY_DIR}/cup-reference.vtp"
    --backend osmesa --subdivision 2 --resolution 128 -q)
set_tests_properties(ITAOPythonReference PROPERTIES
  FIXTURES_SETUP itao_python_reference LABELS "paraview;fast")

function(itao_paraview_test name interpreter script)
  add_test(NAME ${name}
    COMMAND ${interpreter} "${CMAKE_CURRENT_SOURCE_DIR}/${script}"
      --plugin "${plugin}" --data "${data}" --output "${out}/${name}" ${ARGN})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "${common_env}" LABELS "paraview;fast" TIMEOUT 300)
endfunction()

itao_paraview_test(TestPluginProxy ${ITAO_PVPYTHON} TestPluginProxy.py
  --itao "$<TARGET_FILE:itao>")
itao_paraview_test(TestPluginNaN ${ITAO_PVPYTHON} TestPluginNaN.py)
itao_paraview_test(TestPluginAnyDataSet ${ITAO_PVPYTHON} TestPluginAnyDataSet.py)
# The documentation's pvpython property names are on the proxy; the files it cites exist.
itao_paraview_test(TestDocumentedNames ${ITAO_PVPYTHON} TestDocumentedNames.py)
itao_paraview_test(TestPluginPipelinePvpython ${ITAO_PVPYTHON} TestPluginPipeline.py
  --reference "${CMAKE_CURRENT_BINARY_DIR}/cup-reference.vtp")
# pvbatch runs headless without X as long as nothing renders.
itao_paraview_test(TestPluginPipelinePvbatch ${ITAO_PVBATCH} TestPluginPipeline.py
  --reference "${CMAKE_CURRENT_BINARY_DIR}/cup-reference.vtp")
set_tests_properties(TestPluginPipelinePvpython TestPluginPipelinePvbatch PROPERTIES
  FIXTURES_REQUIRED itao_python_reference)
# Each X test gets a server of its own, which picks a free display itself.
set(xvfb "${CMAKE_CURRENT_SOURCE_DIR}/run_under_xvfb.sh")
set(xvfb_pvpython "${xvfb};${ITAO_PVPYTHON}")
itao_paraview_test(TestPluginScreenshot "${xvfb_pvpython}" TestPluginScreenshot.py
  --baseline "${PROJECT_SOURCE_DIR}/Testing/Data/Baseline/TestPluginScreenshot.png")
# The plugin's Python module: itao.camera_at_viewpoint puts the camera at a viewpoint, upright.
itao_paraview_test(TestPluginCamera "${xvfb_pvpython}" TestPluginCamera.py)

# `cmake --install` into a temporary prefix, then the C++ example built
# against it and run, the installed itao, and the installed plugin found
# through PV_PLUGIN_PATH.
set(prefix "${CMAKE_CURRENT_BINARY_DIR}/installed")
add_test(NAME TestInstalledTree
  COMMAND "${CMAKE_COMMAND}"
    "-DBUILD_DIR=${PROJECT_BINARY_DIR}" "-DPREFIX=${prefix}"
    "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}" "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/example"
    "-DVTK_DIR=${VTK_DIR}" "-DGENERATOR=${CMAKE_GENERATOR}"
    "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/TestInstalledTree.cmake")
set_tests_properties(TestInstalledTree PROPERTIES
  FIXTURES_SETUP itao_installed LABELS "paraview;install" TIMEOUT 600
  RESOURCE_LOCK itao_install_prefix)
add_test(NAME TestInstalledPlugin
  COMMAND ${ITAO_PVPYTHON} "${CMAKE_CURRENT_SOURCE_DIR}/TestInstalledPlugin.py"
    --data "${data}" --reference "${CMAKE_CURRENT_BINARY_DIR}/example/cup-example.vtp")
set_tests_properties(TestInstalledPlugin PROPERTIES
  FIXTURES_REQUIRED itao_installed LABELS "paraview;install"
  ENVIRONMENT "${common_env};PV_PLUGIN_PATH=${prefix}/${CMAKE_INSTALL_LIBDIR}/paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins/ITAO"
  RESOURCE_LOCK itao_install_prefix)

# Every picture of the docs is made by Documentation/make_images.sh.
find_program(ITAO_PYTHON3 python3 REQUIRED)
add_test(NAME TestDocumentation
  COMMAND ${ITAO_PYTHON3} "${CMAKE_CURRENT_SOURCE_DIR}/TestDocumentation.py" --root "${PROJECT_SOURCE_DIR}")
set_tests_properties(TestDocumentation PROPERTIES LABELS "fast;docs")

# The pvpython example of the documentation runs as a user would run it.
add_test(NAME TestExampleAmbientOcclusion
  COMMAND ${xvfb} ${ITAO_PVPYTHON} "${PROJECT_SOURCE_DIR}/Documentation/examples/ambient_occlusion.py"
    "${data}/cup.obj" "${out}/example/cup-ao.vtp" "${out}/example/cup-ao.png"
    --subdivision 2 --resolution 128 --size 200)
set_tests_properties(TestExampleAmbientOcclusion PROPERTIES
  ENVIRONMENT "ITAO_PLUGIN=${plugin}" LABELS "paraview;fast" TIMEOUT 300)
# The shading example (a scalar and a model texture times the AO): it checks
# its own arrays and exits with an error when they are not the shaded colours.
add_test(NAME TestExampleShading
  COMMAND ${xvfb} ${ITAO_PVPYTHON} "${PROJECT_SOURCE_DIR}/Documentation/examples/shading_by_ao.py"
    --output-dir "${out}/example-shading" --subdivision 2 --resolution 128 --size 200)
set_tests_properties(TestExampleShading PROPERTIES
  ENVIRONMENT "ITAO_PLUGIN=${plugin}" LABELS "paraview;fast" TIMEOUT 300)

# The plugin inside the ParaView GUI (under Xvfb): the filter runs between two
# GUI renders, and the GUI's pictures show the mesh.
find_program(ITAO_PARAVIEW paraview REQUIRED)
add_test(NAME TestPluginGUI
  COMMAND ${xvfb} ${ITAO_PARAVIEW}
    "--script=${CMAKE_CURRENT_SOURCE_DIR}/TestPluginGUI.py")
set_tests_properties(TestPluginGUI PROPERTIES
  ENVIRONMENT "${common_env};ITAO_PLUGIN=${plugin};ITAO_DATA=${data};ITAO_OUTPUT=${out}/TestPluginGUI"
  LABELS "paraview;fast" TIMEOUT 300)
# What the GUI shows after the Filters menu and Apply with no settings: grey AO, no
# viewpoint sphere (a QtTesting playback; its last script prints the verdict, which
# must be there: a playback that stops early passes nothing).
add_test(NAME TestPluginApplyGUI
  COMMAND ${xvfb} ${ITAO_PARAVIEW} "--data-directory=${CMAKE_CURRENT_SOURCE_DIR}"
    "--test-script=${CMAKE_CURRENT_SOURCE_DIR}/TestPluginApplyGUI.xml" --exit)
set_tests_properties(TestPluginApplyGUI PROPERTIES
  ENVIRONMENT "${common_env};ITAO_PLUGIN=${plugin};ITAO_DATA=${data};ITAO_OUTPUT=${out}/TestPluginApplyGUI"
  PASS_REGULAR_EXPRESSION "TestPluginApplyGUI: passed"
  LABELS "paraview;fast" TIMEOUT 300)

# Parallel ParaView: mpirun -np 2 and 3 pvbatch, pieces from RedistributeDataSet
# (3 ranks, 5 partitions: unequal pieces), against the serial itao result.
find_program(ITAO_MPIEXEC NAMES mpiexec mpirun REQUIRED) # Debian: openmpi-bin
if (ITAO_MPIEXEC)
  add_test(NAME ITAODistributedReference
    COMMAND itao "${data}/cup.obj" -o "${CMAKE_CURRENT_BINARY_DIR}/cup-distributed-reference.vtp"
      --viewpoints "${CMAKE_CURRENT_BINARY_DIR}/cup-distributed-reference-views.vtp"
      --backend osmesa --subdivision 2 --resolution 128 -q)
  set_tests_properties(ITAODistributedReference PROPERTIES
    FIXTURES_SETUP itao_distributed_reference LABELS "paraview;mpi")
  # A rank with an invalid input: every rank stops (no hang), none computes.
  add_test(NAME TestDistributedInvalid
    COMMAND ${ITAO_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
      ${ITAO_PVBATCH} "${CMAKE_CURRENT_SOURCE_DIR}/TestDistributedInvalid.py"
      --plugin "${plugin}" --data "${data}")
  set_tests_properties(TestDistributedInvalid PROPERTIES LABELS "paraview;mpi" TIMEOUT 120
    ENVIRONMENT "${common_env};OMPI_MCA_rmaps_base_oversubscribe=1")
  foreach (case "2;2" "3;5")
    list(GET case 0 np)
    list(GET case 1 partitions)
    add_test(NAME TestDistributed${np}Ranks
      COMMAND ${ITAO_MPIEXEC} --allow-run-as-root --oversubscribe -np ${np}
        ${ITAO_PVBATCH} "${CMAKE_CURRENT_SOURCE_DIR}/TestDistributed.py"
        --plugin "${plugin}" --data "${data}" --output "${out}/TestDistributed${np}"
        --reference "${CMAKE_CURRENT_BINARY_DIR}/cup-distributed-reference.vtp"
        --reference-views "${CMAKE_CURRENT_BINARY_DIR}/cup-distributed-reference-views.vtp"
        --partitions ${partitions} --itao "$<TARGET_FILE:itao>")
    set_tests_properties(TestDistributed${np}Ranks PROPERTIES
      FIXTURES_REQUIRED itao_distributed_reference LABELS "paraview;mpi" TIMEOUT 300
      ENVIRONMENT "${common_env};OMPI_MCA_rmaps_base_oversubscribe=1")
  endforeach ()
endif ()

# ShadedScalar under MPI: one range over all ranks.
if (ITAO_MPIEXEC)
  add_test(NAME TestDistributedShading
    COMMAND ${ITAO_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
      ${ITAO_PVBATCH} "${CMAKE_CURRENT_SOURCE_DIR}/TestDistributedShading.py"
      --plugin "${plugin}" --data "${data}")
  set_tests_properties(TestDistributedShading PROPERTIES LABELS "paraview;mpi" TIMEOUT 300
    ENVIRONMENT "${common_env};OMPI_MCA_rmaps_base_oversubscribe=1")
endif ()

# The VTK module built standalone (no ParaView plugin) with find_package(VTK)
# against the same VTK, and its itao run on a mesh.
add_test(NAME TestStandaloneBuild
  COMMAND "${CMAKE_COMMAND}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/standalone" "-DVTK_DIR=${VTK_DIR}"
    "-DGENERATOR=${CMAKE_GENERATOR}" "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}"
    "-DDATA=${data}" -P "${CMAKE_CURRENT_SOURCE_DIR}/TestStandaloneBuild.cmake")
set_tests_properties(TestStandaloneBuild PROPERTIES LABELS "install" TIMEOUT 900)
