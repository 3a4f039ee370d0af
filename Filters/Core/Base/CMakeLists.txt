# ITAOBase: scene and camera types, maths, welding, topology, the thread pool,
# the atomic file writer and the mesh and image-header readers. Depends on
# nothing else of ITAO.
add_library(ITAOBase STATIC
  itaoTypes.cxx
  itaoMath.cxx
  itaoWeld.cxx
  itaoParallel.cxx
  itaoTopology.cxx
  itaoAtomicFile.cxx
  itaoMeshReader.cxx
  itaoImageHeader.cxx
  )
set_target_properties(ITAOBase PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ITAOBase PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
target_link_libraries(ITAOBase PUBLIC Threads::Threads)
# Log2's loops vectorise fully only when the compiler may assume that sqrt
# sets no errno and that float compares do not trap (neither changes a
# result: ITAO never reads errno or floating-point exception flags).
# -ffp-contract=off keeps the AVX-512 clones (whose ISA has fused
# multiply-adds) to the same bits as the SSE2 and AVX2 ones.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(itaoMath.cxx PROPERTIES
    COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
endif()
