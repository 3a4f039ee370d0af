# ITAOCore: the VTK-free part of ITAO (scene/camera types, the visibility
# backends and the information-channel maths). Built as a static, position
# independent library that the VTK module links privately, and that the unit
# tests, benchmarks and fuzz driver link directly.
add_library(ITAOCore STATIC
  itaoTypes.cxx
  itaoAreaEstimator.cxx
  itaoMath.cxx
  itaoChannel.cxx
  itaoEngine.cxx
  itaoParallel.cxx
  itaoVisibilityCache.cxx
  itaoViewStore.cxx
  itaoEngineRun.cxx
  itaoImportance.cxx
  itaoSaliency.cxx
  itaoWeld.cxx
  itaoTopology.cxx
  itaoPicture.cxx
  itaoGLRenderer.cxx
  itaoOSMesaBackend.cxx
  itaoEGLBackend.cxx
  itaoEmbreeBackend.cxx
  itaoEmbreeScene.cxx
  itaoTexture.cxx
  itaoColorAO.cxx
  itaoClassicAO.cxx
  itaoShading.cxx
  itaoAtomicFile.cxx
  itaoMeshReader.cxx
  itaoImageHeader.cxx
  itaoBackendFactory.cxx
  itaoGPUProbe.cxx
  itaoSceneNormalization.cxx
  itaoCompute.cxx
  )
set_target_properties(ITAOCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ITAOCore PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
target_link_libraries(ITAOCore
  PUBLIC Threads::Threads
  PRIVATE ${CMAKE_DL_LIBS} ITAO::embree ITAO::opencv)
# The estimator's and Log2's loops vectorise fully only when the compiler may
# assume that sqrt sets no errno and that float compares do not trap
# (neither changes a result: ITAO never reads errno or floating-point
# exception flags). -ffp-contract=off keeps the AVX-512 clones (whose ISA
# has fused multiply-adds) to the same bits as the SSE2 and AVX2 ones.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(itaoAreaEstimator.cxx itaoMath.cxx PROPERTIES
    COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
endif()
