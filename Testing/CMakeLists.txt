set(ITAO_TEST_DATA_DIR "${PROJECT_SOURCE_DIR}/Data")
add_subdirectory(Cxx)
