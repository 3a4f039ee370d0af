# The command-line program itao. itaoPicture (the --png picture, rendered
# headless with OSMesa) serves only the program.
add_executable(itao itao.cxx itaoCommandLine.cxx itaoInput.cxx itaoMessageTrap.cxx itaoPicture.cxx)
target_link_libraries(itao PRIVATE
  ITAO::Filters ITAOCore ITAO::opencv
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore
  VTK::IOGeometry VTK::IOPLY VTK::IOXML VTK::IOLegacy VTK::vtksys)
install(TARGETS itao RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
