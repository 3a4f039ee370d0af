# The ParaView plugin ITAO: the server-manager XML of the filter, the
# client-server wrapping of the VTK module ITAO::Filters (built at top level),
# what ParaView shows after Apply (itaoParaViewDefaults, run when the plugin
# loads) and the pvpython module `itao` (importable once the plugin is loaded).
paraview_add_plugin(ITAO
  VERSION "${PROJECT_VERSION}"
  MODULES ITAO::Filters
  SERVER_MANAGER_XML ITAOFilters.xml
  SOURCES itaoParaViewDefaults.cxx itaoParaViewDefaults.h
  INITIALIZERS itaoParaViewDefaultsInitialize
  EXTRA_INCLUDES itaoParaViewDefaults.h
  PYTHON_MODULES itao.py
  # The XML's <Documentation> shows in the properties panel's tooltips and in
  # Help; the generated Qt help (.qch) would need Debian's Qt help tools.
  XML_DOCUMENTATION OFF)
target_link_libraries(ITAO PRIVATE ParaView::RemotingServerManager)
