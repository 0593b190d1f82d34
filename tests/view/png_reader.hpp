// A small PNG reader for the screenshot test: 8-bit RGB or RGBA, not interlaced (what Chromium
// writes), following the PNG specification (chunks, zlib stream, the five row filters). The
// inflate is Boost.Beast's (header-only), so the test needs no image library.
#pragma once

#include <boost/beast/zlib/inflate_stream.hpp>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace gs::test {

/// An image as 8-bit RGB triples, row by row from the top.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;

  [[nodiscard]] const std::uint8_t* at(int x, int y) const {
    return rgb.data() + 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
  }
};

namespace detail {
inline std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}
inline int paeth(int a, int b, int c) {
  const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return a;
  return pb <= pc ? b : c;
}
}  // namespace detail

/// Decodes `png` (the file's bytes). Throws std::runtime_error saying what it cannot read.
inline Image decode_png(std::string_view png) {
  const auto* p = reinterpret_cast<const unsigned char*>(png.data());
  if (png.size() < 8 || std::string_view(png.data(), 8) != std::string_view("\x89PNG\r\n\x1a\n", 8))
    throw std::runtime_error("not a PNG");
  Image img;
  int channels = 0;
  std::string idat;
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const std::uint32_t len = detail::be32(p + at);
    const std::string_view type(png.data() + at + 4, 4);
    if (at + 12 + len > png.size()) throw std::runtime_error("PNG chunk runs past the end");
    const unsigned char* data = p + at + 8;
    if (type == "IHDR") {
      img.width = static_cast<int>(detail::be32(data));
      img.height = static_cast<int>(detail::be32(data + 4));
      const int depth = data[8], colour = data[9], interlace = data[12];
      if (depth != 8 || (colour != 2 && colour != 6) || interlace != 0)
        throw std::runtime_error("PNG: only 8-bit RGB/RGBA without interlace is read here");
      channels = colour == 2 ? 3 : 4;
    } else if (type == "IDAT") {
      idat.append(reinterpret_cast<const char*>(data), len);
    } else if (type == "IEND") {
      break;
    }
    at += 12 + len;
  }
  if (channels == 0 || idat.size() < 2) throw std::runtime_error("PNG without IHDR or IDAT");

  // the zlib stream: a 2-byte header, raw deflate data, an Adler-32 we do not check
  const std::size_t stride = static_cast<std::size_t>(img.width) * static_cast<std::size_t>(channels);
  std::vector<std::uint8_t> raw((stride + 1) * static_cast<std::size_t>(img.height));
  boost::beast::zlib::inflate_stream inflater;
  boost::beast::zlib::z_params zs;
  zs.next_in = idat.data() + 2;
  zs.avail_in = idat.size() - 2;
  zs.next_out = raw.data();
  zs.avail_out = raw.size();
  boost::beast::error_code ec;
  inflater.write(zs, boost::beast::zlib::Flush::finish, ec);
  if (ec && ec != boost::beast::zlib::error::end_of_stream) throw std::runtime_error("PNG inflate: " + ec.message());
  if (zs.total_out != raw.size()) throw std::runtime_error("PNG: image data is short");

  // undo the row filters (none, sub, up, average, paeth), then drop alpha
  std::vector<std::uint8_t> prev(stride, 0), row(stride);
  img.rgb.resize(3 * static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height));
  for (int y = 0; y < img.height; ++y) {
    const std::uint8_t* src = raw.data() + static_cast<std::size_t>(y) * (stride + 1);
    const int filter = src[0];
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= static_cast<std::size_t>(channels) ? row[i - static_cast<std::size_t>(channels)] : 0;
      const int b = prev[i];
      const int c = i >= static_cast<std::size_t>(channels) ? prev[i - static_cast<std::size_t>(channels)] : 0;
      int v = src[1 + i];
      switch (filter) {
        case 0: break;
        case 1: v += a; break;
        case 2: v += b; break;
        case 3: v += (a + b) / 2; break;
        case 4: v += detail::paeth(a, b, c); break;
        default: throw std::runtime_error("PNG: unknown row filter " + std::to_string(filter));
      }
      row[i] = static_cast<std::uint8_t>(v & 0xff);
    }
    for (int x = 0; x < img.width; ++x)
      for (int k = 0; k < 3; ++k)
        img.rgb[3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(img.width) + static_cast<std::size_t>(x)) +
                static_cast<std::size_t>(k)] = row[static_cast<std::size_t>(x * channels + k)];
    prev.swap(row);
  }
  return img;
}

}  // namespace gs::test
