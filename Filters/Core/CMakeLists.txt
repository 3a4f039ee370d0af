# The VTK-free part of ITAO, in four static, position independent libraries.
# Each has its own PUBLIC include directory, so a file finds another
# library's headers only through target_link_libraries: a lower layer cannot
# include a higher one (Testing/Cxx/TestCoreLayers.cmake checks the #include
# lines against these dependencies).
#
#   ITAOBase        scene and camera types, maths, welding, topology, the
#                   thread pool, scene normalisation helpers, file readers
#   ITAOVisibility  the id-image backends (OpenGL via OSMesa/EGL, Embree)
#                   and the backend factory                  -> Base
#   ITAOChannel     the information channel, estimators, importance,
#                   saliency, colour AO, texture, shading, the option table
#                                                            -> Base
#   ITAOEngine      the engine run, its caches, classic AO, itao::Compute
#                                                            -> Channel, Visibility
#
# ITAOCore links the four, for the VTK module, the tests, the benchmarks and
# the fuzz drivers.
add_subdirectory(Base)
add_subdirectory(Visibility)
add_subdirectory(Channel)
add_subdirectory(Engine)

add_library(ITAOCore INTERFACE)
target_link_libraries(ITAOCore INTERFACE
  ITAOEngine ITAOChannel ITAOVisibility ITAOBase)
