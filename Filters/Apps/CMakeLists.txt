# The command-line program itao. itaoPicture (the --image and --depth
# pictures, written with OpenCV) serves only the program.
add_executable(itao itao.cxx itaoCommandLine.cxx itaoInput.cxx itaoPicture.cxx)
target_link_libraries(itao PRIVATE
  ITAO::Filters ITAOCore ITAO::opencv
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore
  VTK::IOGeometry VTK::IOPLY VTK::IOXML VTK::IOLegacy VTK::vtksys)
install(TARGETS itao RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
