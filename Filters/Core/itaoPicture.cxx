// SPDX-License-Identifier: BSD-3-Clause
#include "itaoPicture.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace itao
{

bool WritePicture(const std::string& fileName, const std::vector<uint8_t>& rgb, int width,
  int height, std::string& error)
{
  if (rgb.size() != static_cast<std::size_t>(width) * height * 3)
  {
    error = "picture size mismatch";
    return false;
  }
  const cv::Mat view(height, width, CV_8UC3, const_cast<uint8_t*>(rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(view, bgr, cv::COLOR_RGB2BGR);
  try
  {
    if (!cv::imwrite(fileName, bgr))
    {
      error = "OpenCV could not write " + fileName;
      return false;
    }
  }
  catch (const cv::Exception& e)
  {
    error = "OpenCV could not write " + fileName + ": " + e.what();
    return false;
  }
  return true;
}

} // namespace itao
