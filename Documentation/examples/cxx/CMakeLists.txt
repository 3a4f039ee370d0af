# A VTK application that uses the installed ITAO module:
#
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<ITAO prefix> \
#     -DVTK_DIR=/usr/lib/x86_64-linux-gnu/cmake/paraview-5.11/vtk
#   cmake --build build
#   build/itao_example mesh.obj mesh-ao.vtp
cmake_minimum_required(VERSION 3.16)
project(ITAOExample LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# ITAO was built against ParaView's VTK (Debian's paraview-dev); use the same.
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOGeometry IOXML)
find_package(ITAO 1.0 REQUIRED)

add_executable(itao_example itao_example.cxx)
target_link_libraries(itao_example PRIVATE
  ITAO::Filters VTK::CommonCore VTK::CommonDataModel VTK::IOGeometry VTK::IOXML)
# Initialise the modules' object factories (a no-op for these modules today).
vtk_module_autoinit(TARGETS itao_example MODULES
  ITAO::Filters VTK::CommonCore VTK::CommonDataModel VTK::IOGeometry VTK::IOXML)
