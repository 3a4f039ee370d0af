# The VTK module ITAO::Filters: a thin VTK layer over the VTK-free core.
add_subdirectory(Core)

set(classes
  vtkInformationAmbientOcclusion)

vtk_module_add_module(ITAO::Filters
  CLASSES ${classes}
  SOURCES itaoCellArrays.cxx
  HEADERS itaoCellArrays.h)
vtk_module_link(ITAO::Filters PRIVATE ITAOCore)
