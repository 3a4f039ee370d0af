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

option(ITAO_ENABLE_SANITIZERS "Build with AddressSanitizer and UndefinedBehaviorSanitizer (see Documentation/Reliability.md)" OFF)
if (ITAO_ENABLE_SANITIZERS)
  # float-cast-overflow (not part of "undefined"): a double too large for the
  # integer it is cast to, e.g. an option value or a file's count (issue 24).
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow
    -fno-sanitize-recover=undefined,float-cast-overflow -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
endif ()

find_package(Threads REQUIRED)

set(ITAO_VTK_COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonMisc
  FiltersCore FiltersGeneral FiltersGeometry FiltersModeling ParallelCore
  IOGeometry IOPLY IOXML IOLegacy)

if (ITAO_BUILD_PLUGIN)
  find_package(ParaView 5.11 REQUIRED COMPONENTS RemotingServerManager)
  # Debian's ParaView is built with MPI: a plugin links ParaView::RemotingCore,
  # whose private dependencies (VTK::ParallelMPI -> VTK::mpi) name MPI::MPI_C
  # for the linker's -rpath-link. Without MPI's development files (17 Debian
  # packages, gfortran included) that name is only a placeholder: libmpi comes
  # at run time through ParaView's own libraries.
  if (NOT TARGET MPI::MPI_C)
    add_library(MPI::MPI_C INTERFACE IMPORTED)
  endif ()
  # ParaView brings its own VTK; the components above come through it.
  find_package(VTK REQUIRED COMPONENTS ${ITAO_VTK_COMPONENTS} PATHS "${ParaView_DIR}/vtk" NO_DEFAULT_PATH)
else ()
  find_package(VTK REQUIRED COMPONENTS ${ITAO_VTK_COMPONENTS})
endif ()

# Embree 3 and OpenCV: the imported targets the core links.
include("${CMAKE_CURRENT_SOURCE_DIR}/CMake/ITAOCoreDependencies.cmake")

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

# Installed programs find the installed libITAOFilters beside them.
if (NOT APPLE)
  set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif ()
add_subdirectory(Filters/Apps)

# The CMake package of the installed module: find_package(ITAO) gives ITAO::Filters.
set(ITAO_PLUGIN_INSTALL_DIR
  "${CMAKE_INSTALL_LIBDIR}/paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins/ITAO")
include(CMakePackageConfigHelpers)
configure_package_config_file(CMake/ITAOConfig.cmake.in
  "${PROJECT_BINARY_DIR}/ITAOConfig.cmake"
  INSTALL_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/ITAO"
  PATH_VARS ITAO_PLUGIN_INSTALL_DIR)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/ITAOConfigVersion.cmake"
  COMPATIBILITY SameMajorVersion)
install(FILES
  "${PROJECT_BINARY_DIR}/ITAOConfig.cmake"
  "${PROJECT_BINARY_DIR}/ITAOConfigVersion.cmake"
  DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/ITAO")

# The ParaView plugin (Plugin/), installed where ParaView's plugins live:
# <prefix>/lib/paraview-5.11/plugins/ITAO/ITAO.so.
if (ITAO_BUILD_PLUGIN)
  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS itao_plugins
    ENABLE_BY_DEFAULT ON
    HIDE_PLUGINS_FROM_CACHE ON)
  paraview_plugin_build(
    PLUGINS ${itao_plugins}
    LIBRARY_SUBDIRECTORY "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins"
    PLUGINS_FILE_NAME "itao.plugins.xml"
    TARGET ITAO::paraview_plugins
    INSTALL_EXPORT ITAOParaViewPlugins
    CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/ITAO"
    DISABLE_XML_DOCUMENTATION ON)
endif ()

if (ITAO_BUILD_TESTING)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(Testing)
endif ()
if (ITAO_BUILD_BENCHMARKS)
  add_subdirectory(Testing/Benchmarks)
endif ()
