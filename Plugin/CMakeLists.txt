# The ParaView plugin ITAO: the server-manager XML of the filter, and the
# client-server wrapping of the VTK module ITAO::Filters (built at top level).
paraview_add_plugin(ITAO
  VERSION "${PROJECT_VERSION}"
  MODULES ITAO::Filters
  SERVER_MANAGER_XML ITAOFilters.xml
  # The XML's <Documentation> shows in the properties panel's tooltips and in
  # Help; the generated Qt help (.qch) would need Debian's Qt help tools.
  XML_DOCUMENTATION OFF)
