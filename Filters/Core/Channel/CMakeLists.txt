# ITAOChannel: the information channel and its measures, the area
# estimators, importance, saliency, colour AO, the texture reader, shading
# and the option table. Depends on ITAOBase.
add_library(ITAOChannel STATIC
  itaoAreaEstimator.cxx
  itaoChannel.cxx
  itaoViewHistogram.cxx
  itaoImportance.cxx
  itaoSaliency.cxx
  itaoColorAO.cxx
  itaoTexture.cxx
  itaoShading.cxx
  )
set_target_properties(ITAOChannel PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ITAOChannel PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
target_link_libraries(ITAOChannel
  PUBLIC ITAOBase
  PRIVATE ITAO::opencv)
# The estimator's loops vectorise fully only when the compiler may assume
# that sqrt sets no errno and that float compares do not trap (neither
# changes a result: ITAO never reads errno or floating-point exception
# flags). -ffp-contract=off keeps the AVX-512 clones (whose ISA has fused
# multiply-adds) to the same bits as the SSE2 and AVX2 ones.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(itaoAreaEstimator.cxx PROPERTIES
    COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
endif()
