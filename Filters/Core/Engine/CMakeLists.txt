# ITAOEngine: the engine run and its passes, the view store and the
# visibility and histogram caches, classic (ray-traced) AO, scene
# normalisation and the entry point itao::Compute. Depends on ITAOChannel
# and ITAOVisibility.
add_library(ITAOEngine STATIC
  itaoEngine.cxx
  itaoEngineRun.cxx
  itaoViewStore.cxx
  itaoVisibilityCache.cxx
  itaoClassicAO.cxx
  itaoSceneNormalization.cxx
  itaoCompute.cxx
  )
set_target_properties(ITAOEngine PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ITAOEngine PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
target_link_libraries(ITAOEngine PUBLIC ITAOChannel ITAOVisibility ITAOBase)
