# Unit tests of the VTK-free core (ITAOCore).
function(itao_core_test name)
  add_executable(${name} ${name}.cxx)
  target_link_libraries(${name} PRIVATE ITAOCore GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE "ITAO_DATA_DIR=\"${ITAO_TEST_DATA_DIR}\"")
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS "fast;core")
endfunction()

itao_core_test(TestCamera)
itao_core_test(TestChannel)
itao_core_test(TestOSMesaBackend)
itao_core_test(TestEmbreeBackend)
