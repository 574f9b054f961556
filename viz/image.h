#pragma once
/// @file
/// An 8-bit RGB picture in memory, and what is done with whole pictures: tiling panels into one
/// and writing PNG files.

#include <cstdint>
#include <string>
#include <vector>

namespace viz {

/// An sRGB colour, 0..255 per channel.
struct Color {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Color& o) const { return r == o.r && g == o.g && b == o.b; }
  bool operator!=(const Color& o) const { return !(*this == o); }
  /// "Color{r, g, b}".
  std::string ToString() const;
};

/// Row-major RGB pixels, row 0 at the top: pixel (x, y) is rgb[3 (y width + x) + {0, 1, 2}].
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;

  /// A width x height image filled with `fill`. Throws std::invalid_argument for a size < 1.
  static Image Filled(int width, int height, Color fill);
  /// The colour of pixel (x, y); throws std::out_of_range outside the image.
  Color At(int x, int y) const;
  /// False (with the reason in *error when non-null) unless width, height >= 1 and rgb holds
  /// exactly 3 width height bytes.
  bool IsValid(std::string* error) const;
};

/// Lays `panels` out left to right, top to bottom, `columns` to a row, each centred in a cell as
/// large as the largest panel, with `gap_px` of `background` between cells and around the border.
/// Throws std::invalid_argument when `panels` is empty, `columns` < 1, `gap_px` < 0 or a panel is
/// not valid.
Image Tile(const std::vector<Image>& panels, int columns, Color background = {255, 255, 255},
           int gap_px = 4);

/// Writes `image` as an 8-bit RGB PNG, atomically (model::WriteFileAtomically): on failure no file
/// is left and std::runtime_error names `path`. Throws std::invalid_argument for an invalid image.
void WritePng(const std::string& path, const Image& image);

}  // namespace viz
