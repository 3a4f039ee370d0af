cmake_minimum_required(VERSION 3.16)
project(ITAO VERSION 1.0.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
include(GNUInstallDirs)
# ParaView plugins and VTK modules must be shared libraries.
set(BUILD_SHARED_LIBS ON)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

option(ITAO_BUILD_PLUGIN "Build the ParaView plugin (needs the ParaView SDK); OFF builds the VTK module alone with find_package(VTK)" ON)
option(ITAO_BUILD_TESTING "Build the tests" ON)
option(ITAO_BUILD_BENCHMARKS "Build the on-demand benchmarks of Testing/Benchmarks" OFF)

find_package(Threads REQUIRED)

set(ITAO_VTK_COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonMisc
  FiltersCore FiltersGeneral FiltersModeling
  IOGeometry IOPLY IOXML IOLegacy)

if (ITAO_BUILD_PLUGIN)
  find_package(ParaView 5.11 REQUIRED COMPONENTS RemotingServerManager)
  # ParaView brings its own VTK; the components above come through it.
  find_package(VTK REQUIRED COMPONENTS ${ITAO_VTK_COMPONENTS} PATHS "${ParaView_DIR}/vtk" NO_DEFAULT_PATH)
else ()
  find_package(VTK REQUIRED COMPONENTS ${ITAO_VTK_COMPONENTS})
endif ()

# Embree 3 (Debian: libembree-dev).
find_package(embree 3 REQUIRED)
add_library(ITAO::embree INTERFACE IMPORTED)
target_link_libraries(ITAO::embree INTERFACE embree)

# OpenCV core, imgproc and imgcodecs (Debian: libopencv-imgcodecs-dev and
# libopencv-imgproc-dev; the full libopencv-dev would pull in a second VTK).
find_path(ITAO_OPENCV_INCLUDE_DIR opencv2/imgcodecs.hpp PATH_SUFFIXES opencv4 REQUIRED)
add_library(ITAO::opencv INTERFACE IMPORTED)
target_include_directories(ITAO::opencv INTERFACE "${ITAO_OPENCV_INCLUDE_DIR}")
foreach (lib opencv_core opencv_imgproc opencv_imgcodecs)
  find_library(ITAO_${lib}_LIBRARY ${lib} REQUIRED)
  target_link_libraries(ITAO::opencv INTERFACE "${ITAO_${lib}_LIBRARY}")
endforeach ()

# The VTK module ITAO::Filters (it builds the VTK-free core in Filters/Core).
vtk_module_scan(
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
  REQUEST_MODULES ITAO::Filters
  PROVIDES_MODULES itao_modules
  ENABLE_TESTS OFF)
vtk_module_build(
  MODULES ${itao_modules}
  INSTALL_EXPORT ITAO
  INSTALL_HEADERS ON
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/ITAO"
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/ITAO"
  VERSION "${PROJECT_VERSION}")

add_subdirectory(Filters/Apps)

if (ITAO_BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(Testing)
endif ()
if (ITAO_BUILD_BENCHMARKS)
  add_subdirectory(Testing/Benchmarks)
endif ()
