#include "viz/image.h"

#include <png.h>

#include <algorithm>
#include <ostream>
#include <stdexcept>

#include "model/atomic_file.h"

namespace viz {
namespace internal {
namespace {

void CheckValid(const std::string& what, const Image& image) {
  std::string error;
  if (!image.IsValid(&error)) throw std::invalid_argument(what + ": " + error);
}

}  // namespace
}  // namespace internal

std::string Color::ToString() const {
  return "Color{" + std::to_string(r) + ", " + std::to_string(g) + ", " + std::to_string(b) + "}";
}

Image Image::Filled(int width, int height, Color fill) {
  if (width < 1 || height < 1) {
    throw std::invalid_argument("Image::Filled: size must be >= 1; got " + std::to_string(width) +
                                "x" + std::to_string(height));
  }
  Image image;
  image.width = width;
  image.height = height;
  image.rgb.resize(3 * static_cast<size_t>(width) * height);
  for (size_t i = 0; i < image.rgb.size(); i += 3) {
    image.rgb[i] = fill.r;
    image.rgb[i + 1] = fill.g;
    image.rgb[i + 2] = fill.b;
  }
  return image;
}

Color Image::At(int x, int y) const {
  if (x < 0 || x >= width || y < 0 || y >= height) {
    throw std::out_of_range("Image::At: pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                            ") outside " + std::to_string(width) + "x" + std::to_string(height));
  }
  const size_t i = 3 * (static_cast<size_t>(y) * width + x);
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

bool Image::IsValid(std::string* error) const {
  if (width >= 1 && height >= 1 && rgb.size() == 3 * static_cast<size_t>(width) * height) {
    return true;
  }
  if (error) {
    *error = "image must be at least 1x1 with 3 bytes per pixel; got " + std::to_string(width) +
             "x" + std::to_string(height) + " with " + std::to_string(rgb.size()) + " bytes";
  }
  return false;
}

Image Tile(const std::vector<Image>& panels, int columns, Color background, int gap_px) {
  if (panels.empty()) throw std::invalid_argument("Tile: no panels");
  if (columns < 1) {
    throw std::invalid_argument("Tile: columns must be >= 1; got " + std::to_string(columns));
  }
  if (gap_px < 0) {
    throw std::invalid_argument("Tile: gap_px must be >= 0; got " + std::to_string(gap_px));
  }
  int cell_w = 0, cell_h = 0;
  for (size_t i = 0; i < panels.size(); ++i) {
    internal::CheckValid("Tile: panel " + std::to_string(i), panels[i]);
    cell_w = std::max(cell_w, panels[i].width);
    cell_h = std::max(cell_h, panels[i].height);
  }
  const int n = static_cast<int>(panels.size());
  const int cols = std::min(columns, n);
  const int rows = (n + cols - 1) / cols;
  Image out = Image::Filled(cols * cell_w + (cols + 1) * gap_px,
                            rows * cell_h + (rows + 1) * gap_px, background);
  for (int i = 0; i < n; ++i) {
    const Image& p = panels[i];
    const int x0 = gap_px + (i % cols) * (cell_w + gap_px) + (cell_w - p.width) / 2;
    const int y0 = gap_px + (i / cols) * (cell_h + gap_px) + (cell_h - p.height) / 2;
    for (int y = 0; y < p.height; ++y) {
      std::copy_n(&p.rgb[3 * static_cast<size_t>(y) * p.width], 3 * p.width,
                  &out.rgb[3 * (static_cast<size_t>(y0 + y) * out.width + x0)]);
    }
  }
  return out;
}

void WritePng(const std::string& path, const Image& image) {
  internal::CheckValid("WritePng: " + path, image);
  // libpng's simplified API, straight from the RGB rows (no OpenCV image codecs: they load some
  // 120 more shared libraries, GDAL's among them, which would take ~0.3 s of every start).
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  png.flags = PNG_IMAGE_FLAG_FAST;  // larger files, written several times faster
  png_alloc_size_t size = 0;
  std::vector<std::uint8_t> bytes;
  if (png_image_write_to_memory(&png, nullptr, &size, 0, image.rgb.data(), 0, nullptr)) {
    bytes.resize(size);
    if (!png_image_write_to_memory(&png, bytes.data(), &size, 0, image.rgb.data(), 0, nullptr)) {
      bytes.clear();
    }
  }
  if (bytes.empty()) {
    const std::string why = png.message;
    png_image_free(&png);
    throw std::runtime_error(path + ": PNG encoding failed: " + why);
  }
  bytes.resize(size);
  model::WriteFileAtomically(
      path,
      [&bytes](std::ostream& out) {
        out.write(reinterpret_cast<const char*>(bytes.data()),
                  static_cast<std::streamsize>(bytes.size()));
      },
      /*binary=*/true);
}

}  // namespace viz
