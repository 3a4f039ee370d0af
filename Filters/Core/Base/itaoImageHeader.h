// SPDX-License-Identifier: BSD-3-Clause
/**
 * @file itaoImageHeader.h
 * @brief The size an image file declares, read from its header before any
 *        decoding, and the limit on it: a 1 MB PNG can declare 32768 x 32768
 *        pixels and make a decoder allocate gigabytes.
 *
 * Parsed here rather than asked of OpenCV: OpenCV 4.6 (Debian 12) has no
 * header-only query (cv::ImageCollection came later), and its own limit
 * (OPENCV_IO_MAX_IMAGE_PIXELS, 2^30 pixels by default) is read once when the
 * library loads, far above what ITAO wants. PNG (IHDR), JPEG (the first SOFn
 * marker), BMP (info header) and TIFF (the first IFD's ImageWidth and
 * ImageLength) are the formats the texture loaders accept.
 */
#ifndef itaoImageHeader_h
#define itaoImageHeader_h

#include <cstdint>
#include <string>
#include <vector>

namespace itao
{

/**
 * The width and height that the image in `bytes` declares (PNG, JPEG, BMP,
 * TIFF). False with `why` set when the header is missing, truncated or
 * declares a zero size.
 */
bool ReadImageSize(const std::vector<unsigned char>& bytes, uint64_t& width, uint64_t& height,
  std::string& why);

/**
 * The most pixels an image may declare: the environment variable
 * ITAO_MAX_IMAGE_PIXELS (a positive integer) if set and valid, else
 * 8192 x 8192 = 67,108,864 (about 2.7 GB of working memory while a texture is
 * decoded and converted to float RGB).
 */
uint64_t MaxImagePixels();

/**
 * ReadImageSize, then the limit: false with `why` (naming the size, the limit
 * and ITAO_MAX_IMAGE_PIXELS) for an image that declares more pixels.
 */
bool CheckImageSize(const std::vector<unsigned char>& bytes, std::string& why);

} // namespace itao

#endif
