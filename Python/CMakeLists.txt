# The Python extension itao._itao: the VTK-free core (Filters/Core) bound
# with nanobind. Standalone: it needs neither VTK nor ParaView, only what
# Core links (Embree 3, OpenCV core/imgproc/imgcodecs, threads); OSMesa and
# EGL are loaded at run time by Core, never linked. scikit-build-core runs
# it (pyproject.toml at the repository root).
cmake_minimum_required(VERSION 3.16...3.30)
project(itao_python LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(nanobind CONFIG QUIET)
if (NOT nanobind_FOUND)
  execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
    OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT)
  find_package(nanobind CONFIG REQUIRED)
endif ()
find_package(Threads REQUIRED)

# The imported targets the core's libraries link (the top-level
# CMakeLists.txt defines the same ones for the VTK build).
find_package(embree 3 REQUIRED)
if (NOT TARGET ITAO::embree)
  add_library(ITAO::embree INTERFACE IMPORTED)
  target_link_libraries(ITAO::embree INTERFACE embree)
endif ()
if (NOT TARGET ITAO::opencv)
  find_path(ITAO_OPENCV_INCLUDE_DIR opencv2/imgcodecs.hpp PATH_SUFFIXES opencv4 REQUIRED)
  add_library(ITAO::opencv INTERFACE IMPORTED)
  target_include_directories(ITAO::opencv INTERFACE "${ITAO_OPENCV_INCLUDE_DIR}")
  foreach (lib opencv_core opencv_imgproc opencv_imgcodecs)
    find_library(ITAO_${lib}_LIBRARY ${lib} REQUIRED)
    target_link_libraries(ITAO::opencv INTERFACE "${ITAO_${lib}_LIBRARY}")
  endforeach ()
endif ()

# The core itself, built from its own CMake files without VTK: the static,
# position independent libraries ITAOBase, ITAOVisibility, ITAOChannel and
# ITAOEngine (Documentation/Architecture.md), and ITAOCore, the INTERFACE
# target that links the four.
set(ITAO_CORE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/Core")
add_subdirectory("${ITAO_CORE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/Core" EXCLUDE_FROM_ALL)

nanobind_add_module(_itao NB_STATIC src/itaoPythonModule.cxx)
target_link_libraries(_itao PRIVATE ITAOCore)
install(TARGETS _itao LIBRARY DESTINATION itao)
