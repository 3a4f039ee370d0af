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

# The imported targets the core's libraries link (shared with the VTK build).
include("${CMAKE_CURRENT_SOURCE_DIR}/../CMake/ITAOCoreDependencies.cmake")

# The core itself, built from its own CMake files without VTK: the static,
# position independent libraries ITAOBase, ITAOVisibility, ITAOChannel and
# ITAOEngine (Documentation/Architecture.md), and ITAOCore, the INTERFACE
# target that links the four.
set(ITAO_CORE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/Core")
add_subdirectory("${ITAO_CORE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/Core" EXCLUDE_FROM_ALL)

nanobind_add_module(_itao NB_STATIC src/itaoPythonModule.cxx)
target_link_libraries(_itao PRIVATE ITAOCore)
install(TARGETS _itao LIBRARY DESTINATION itao)
