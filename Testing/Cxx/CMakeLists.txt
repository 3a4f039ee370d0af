# Unit tests of the VTK-free core. Each links only the core library it tests
# (ITAOBase, ITAOVisibility, ITAOChannel or ITAOEngine; their headers are
# found only through that link, so a Base test cannot reach the engine) and
# carries that library's name as a label: ctest -L ITAOChannel.
#   itao_core_test(<name> <library> [<more libraries>...])
function(itao_core_test name library)
  add_executable(${name} ${name}.cxx)
  target_link_libraries(${name} PRIVATE ${library} ${ARGN} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE "ITAO_DATA_DIR=\"${ITAO_TEST_DATA_DIR}\"")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "fast;core;${library}")
endfunction()

# No core library includes a header of a library it does not depend on
# (Filters/Core/CMakeLists.txt declares the layers).
set(layer_args)
foreach (lib ITAOBase ITAOVisibility ITAOChannel ITAOEngine)
  get_target_property(dir ${lib} SOURCE_DIR)
  get_target_property(deps ${lib} LINK_LIBRARIES)
  string(REPLACE ";" "," deps "${deps}")
  list(APPEND layer_args "-D${lib}_DIR=${dir}" "-D${lib}_DEPENDS=${deps}")
endforeach ()
add_test(NAME TestCoreLayers
  COMMAND "${CMAKE_COMMAND}" "-DLIBRARIES=ITAOBase,ITAOVisibility,ITAOChannel,ITAOEngine"
    ${layer_args} -P "${CMAKE_CURRENT_SOURCE_DIR}/TestCoreLayers.cmake")
set_tests_properties(TestCoreLayers PROPERTIES LABELS "fast;core")

itao_core_test(TestCamera ITAOBase)
itao_core_test(TestChannel ITAOChannel)
itao_core_test(TestAreaEstimator ITAOChannel ITAOVisibility)
itao_core_test(TestOSMesaBackend ITAOVisibility)
itao_core_test(TestEmbreeBackend ITAOVisibility)
target_link_libraries(TestEmbreeBackend PRIVATE ITAO::embree)
itao_core_test(TestEGLBackend ITAOVisibility)
itao_core_test(TestImportanceCore ITAOEngine)
itao_core_test(TestDistributedCore ITAOEngine)
itao_core_test(TestCellOrderCore ITAOEngine)
itao_core_test(TestParallel ITAOEngine)
itao_core_test(TestWeld ITAOBase)
itao_core_test(TestComputeCore ITAOEngine)
itao_core_test(TestTopology ITAOBase)
itao_core_test(TestAtomicFile ITAOBase)
set_tests_properties(TestAtomicFile PROPERTIES LABELS "fast;core;ITAOBase;reliability")

# Tests of the VTK filter and the itao program.
function(itao_filter_test name)
  cmake_parse_arguments(arg "" "" "LABELS" ${ARGN})
  add_executable(${name} ${name}.cxx)
  target_link_libraries(${name} PRIVATE
    ITAO::Filters ITAOCore GTest::gtest GTest::gtest_main
    VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::FiltersGeneral
    VTK::IOGeometry VTK::IOXML VTK::IOPLY VTK::IOLegacy)
  target_compile_definitions(${name} PRIVATE
    "ITAO_DATA_DIR=\"${ITAO_TEST_DATA_DIR}\""
    "ITAO_EXECUTABLE=\"$<TARGET_FILE:itao>\""
    "ITAO_TEST_OUTPUT_DIR=\"${CMAKE_CURRENT_BINARY_DIR}/output\"")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "${arg_LABELS}")
endfunction()

itao_filter_test(TestFilterAnalytic LABELS fast filter)
itao_filter_test(TestFilterBunny LABELS filter)
itao_filter_test(TestImportance LABELS fast filter)
itao_filter_test(TestCLI LABELS fast cli)
itao_filter_test(TestFilterEGL LABELS fast filter)
itao_filter_test(TestAppearance LABELS fast filter)
target_link_libraries(TestCLI PRIVATE ITAO::opencv)

# Colour ambient occlusion (texture on the viewpoint sphere).
itao_core_test(TestColorAOTexture ITAOChannel)
target_link_libraries(TestColorAOTexture PRIVATE ITAO::opencv)
target_compile_definitions(TestColorAOTexture PRIVATE
  "ITAO_TEST_OUTPUT_DIR=\"${CMAKE_CURRENT_BINARY_DIR}/output\"")
itao_filter_test(TestColorAOFilter LABELS fast filter)
target_link_libraries(TestColorAOFilter PRIVATE ITAO::opencv)
itao_filter_test(TestColorAOCLI LABELS fast cli)
target_link_libraries(TestColorAOCLI PRIVATE ITAO::opencv)

# Classic (ray-traced) ambient occlusion and the generalised (Tsallis) measures on meshes.
itao_filter_test(TestClassicAO LABELS fast filter)
itao_filter_test(TestGeneralizedMI LABELS fast filter)

# Reliability (issue 6): awkward input, composite data, execution.
itao_filter_test(TestReliabilityInput LABELS fast filter reliability)
itao_filter_test(TestReliabilityExecution LABELS fast filter reliability)
itao_filter_test(TestReliabilityProperties LABELS fast filter reliability)

# Any data set in (issue 20): grids are replaced by their outer surface.
itao_filter_test(TestFilterAnyDataSet LABELS fast filter)
target_link_libraries(TestFilterAnyDataSet PRIVATE VTK::FiltersGeometry)
itao_filter_test(TestCLIDataSets LABELS fast cli)
itao_filter_test(TestCLIOutputs LABELS fast cli reliability)
target_link_libraries(TestCLIDataSets PRIVATE VTK::FiltersGeometry)

# Shading by the AO (issue 20, item 6): a scalar through a colour map, or the
# model's texture, times the point InformationAO.
itao_core_test(TestShadingCore ITAOChannel)
itao_filter_test(TestShadingFilter LABELS fast filter)
target_link_libraries(TestShadingFilter PRIVATE ITAO::opencv)
itao_filter_test(TestShadingCLI LABELS fast cli)
target_link_libraries(TestShadingCLI PRIVATE ITAO::opencv)

# Interactive tuning (issue 21): the visibility kept across executions and time steps.
itao_filter_test(TestVisibilityReuse LABELS fast filter)
itao_core_test(TestVisibilityCacheCore ITAOEngine)

# Reliability at the edges (issue 24): ITAO's own mesh readers against VTK's.
itao_filter_test(TestMeshReaders LABELS fast reliability)
itao_filter_test(TestInputSafety LABELS fast cli reliability)
target_link_libraries(TestInputSafety PRIVATE ITAO::opencv)
