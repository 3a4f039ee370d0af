// SPDX-License-Identifier: BSD-3-Clause
#include "itaoImageHeader.h"

#include <cstdlib>
#include <cstring>

namespace itao
{

namespace
{

uint32_t BE32(const unsigned char* p)
{
  return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | uint32_t(p[3]);
}

uint32_t Get(const unsigned char* p, int n, bool little)
{
  uint32_t v = 0;
  for (int k = 0; k < n; ++k)
  {
    v |= uint32_t(p[little ? k : n - 1 - k]) << (8 * k);
  }
  return v;
}

bool PNGSize(const std::vector<unsigned char>& b, uint64_t& w, uint64_t& h, std::string& why)
{
  if (b.size() < 24 || std::memcmp(&b[12], "IHDR", 4) != 0)
  {
    why = "PNG without an IHDR header";
    return false;
  }
  w = BE32(&b[16]);
  h = BE32(&b[20]);
  return true;
}

bool JPEGSize(const std::vector<unsigned char>& b, uint64_t& w, uint64_t& h, std::string& why)
{
  std::size_t pos = 2;
  while (pos + 4 <= b.size())
  {
    if (b[pos] != 0xff)
    {
      why = "JPEG with a broken marker at byte " + std::to_string(pos);
      return false;
    }
    const unsigned char m = b[pos + 1];
    if (m == 0xff)
    {
      ++pos; // fill byte
      continue;
    }
    if (m == 0x01 || (m >= 0xd0 && m <= 0xd7))
    {
      pos += 2;
      continue;
    }
    if (m == 0xd9 || m == 0xda)
    {
      break; // end of image or start of scan before any frame header
    }
    const std::size_t length = (std::size_t(b[pos + 2]) << 8) | b[pos + 3];
    const bool sof = m >= 0xc0 && m <= 0xcf && m != 0xc4 && m != 0xc8 && m != 0xcc;
    if (sof)
    {
      if (pos + 9 > b.size() || length < 7)
      {
        break;
      }
      h = (uint64_t(b[pos + 5]) << 8) | b[pos + 6];
      w = (uint64_t(b[pos + 7]) << 8) | b[pos + 8];
      return true;
    }
    if (length < 2)
    {
      why = "JPEG with a segment of length " + std::to_string(length);
      return false;
    }
    pos += 2 + length;
  }
  why = "JPEG without a frame header (SOF marker)";
  return false;
}

bool BMPSize(const std::vector<unsigned char>& b, uint64_t& w, uint64_t& h, std::string& why)
{
  if (b.size() < 26)
  {
    why = "BMP shorter than its headers";
    return false;
  }
  const uint32_t header = Get(&b[14], 4, true);
  if (header == 12)
  {
    w = Get(&b[18], 2, true);
    h = Get(&b[20], 2, true);
    return true;
  }
  const int32_t sw = static_cast<int32_t>(Get(&b[18], 4, true));
  const int32_t sh = static_cast<int32_t>(Get(&b[22], 4, true));
  w = sw < 0 ? 0 : static_cast<uint64_t>(sw);
  h = sh < 0 ? static_cast<uint64_t>(-static_cast<int64_t>(sh)) : static_cast<uint64_t>(sh);
  return true;
}

bool TIFFSize(const std::vector<unsigned char>& b, uint64_t& w, uint64_t& h, std::string& why)
{
  const bool little = b[0] == 'I';
  const uint64_t ifd = Get(&b[4], 4, little);
  if (ifd + 2 > b.size())
  {
    why = "TIFF whose first directory is past the end of the file";
    return false;
  }
  const uint64_t n = Get(&b[ifd], 2, little);
  w = h = 0;
  for (uint64_t k = 0; k < n && ifd + 2 + 12 * (k + 1) <= b.size(); ++k)
  {
    const unsigned char* e = &b[ifd + 2 + 12 * k];
    const uint32_t tag = Get(e, 2, little), type = Get(e + 2, 2, little);
    const uint64_t value = type == 3 ? Get(e + 8, 2, little) : Get(e + 8, 4, little);
    if (tag == 256)
      w = value;
    else if (tag == 257)
      h = value;
  }
  return true;
}

} // namespace

bool ReadImageSize(const std::vector<unsigned char>& bytes, uint64_t& width, uint64_t& height,
  std::string& why)
{
  width = height = 0;
  auto starts = [&bytes](const char* m, std::size_t n) {
    return bytes.size() >= n && std::memcmp(bytes.data(), m, n) == 0;
  };
  bool ok = false;
  if (starts("\x89PNG\r\n\x1a\n", 8))
    ok = PNGSize(bytes, width, height, why);
  else if (starts("\xff\xd8\xff", 3))
    ok = JPEGSize(bytes, width, height, why);
  else if (starts("BM", 2))
    ok = BMPSize(bytes, width, height, why);
  else if ((starts("II*\0", 4) || starts("MM\0*", 4)) && bytes.size() >= 8)
    ok = TIFFSize(bytes, width, height, why);
  else
    why = "not a PNG, JPEG, BMP or TIFF header";
  if (ok && (width == 0 || height == 0))
  {
    why = "the header declares an empty image (" + std::to_string(width) + " x " +
      std::to_string(height) + ")";
    ok = false;
  }
  return ok;
}

uint64_t MaxImagePixels()
{
  if (const char* env = std::getenv("ITAO_MAX_IMAGE_PIXELS"))
  {
    char* end = nullptr;
    const unsigned long long v = std::strtoull(env, &end, 10);
    if (end != env && *end == 0 && v > 0)
    {
      return v;
    }
  }
  return uint64_t(8192) * 8192;
}

bool CheckImageSize(const std::vector<unsigned char>& bytes, std::string& why)
{
  uint64_t w = 0, h = 0;
  if (!ReadImageSize(bytes, w, h, why))
  {
    return false;
  }
  const uint64_t limit = MaxImagePixels();
  if (w > limit || h > limit || w * h > limit)
  {
    why = "the image declares " + std::to_string(w) + " x " + std::to_string(h) +
      " pixels, more than the limit of " + std::to_string(limit) +
      " (raise it with ITAO_MAX_IMAGE_PIXELS)";
    return false;
  }
  return true;
}

} // namespace itao
