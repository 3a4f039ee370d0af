# ITAOVisibility: the id-image backends (OpenGL 3.3 through OSMesa or EGL,
# both loaded at run time with dlopen, and Embree ray casting) and the
# backend factory with its GPU probe (Auto). Depends on ITAOBase.
add_library(ITAOVisibility STATIC
  itaoGLRenderer.cxx
  itaoOSMesaBackend.cxx
  itaoEGLBackend.cxx
  itaoEmbreeBackend.cxx
  itaoEmbreeScene.cxx
  itaoBackendFactory.cxx
  itaoGPUProbe.cxx
  )
set_target_properties(ITAOVisibility PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(ITAOVisibility PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>")
# itaoEmbreeScene.h and itaoEmbreeUtilities.h include Embree's header.
target_link_libraries(ITAOVisibility
  PUBLIC ITAOBase ITAO::embree
  PRIVATE ${CMAKE_DL_LIBS})
