# The command-line program itao.
add_executable(itao itao.cxx itaoCommandLine.cxx itaoInput.cxx itaoMessageTrap.cxx)
target_link_libraries(itao PRIVATE
  ITAO::Filters ITAOCore
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore
  VTK::IOGeometry VTK::IOPLY VTK::IOXML VTK::IOLegacy VTK::vtksys)
install(TARGETS itao RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
