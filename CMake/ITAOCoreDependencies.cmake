# The imported targets that ITAO's VTK-free core (Filters/Core) links:
# ITAO::embree (Embree 3; Debian: libembree-dev) and ITAO::opencv (OpenCV
# core, imgproc and imgcodecs; Debian: libopencv-imgcodecs-dev and
# libopencv-imgproc-dev: the full libopencv-dev would pull in a second VTK).
# Included by the top-level CMakeLists.txt and by Python/CMakeLists.txt.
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
