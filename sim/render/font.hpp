// A glyph atlas of a TrueType font (FreeType), for the HUD's real text: printable ASCII rasterized
// once at one pixel size into a single-channel coverage bitmap.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace zerog::render {

class FontAtlas {
 public:
  struct Glyph {
    int x{0}, y{0}, w{0}, h{0};  // rectangle in the atlas, pixels
    int bearing_x{0}, bearing_y{0};
    int advance{0};
  };
  // Throws std::runtime_error naming the file when it cannot be read as a font.
  FontAtlas(const std::string& path, int pixel_height);

  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<unsigned char>& coverage() const { return coverage_; }  // row 0 = top
  const Glyph& glyph(char c) const;
  int line_height() const { return line_height_; }
  int ascender() const { return ascender_; }
  int TextWidth(const std::string& s) const;

 private:
  int width_{512}, height_{0};
  int line_height_{0}, ascender_{0};
  std::vector<unsigned char> coverage_;
  std::array<Glyph, 95> glyphs_{};  // ' ' .. '~'
};

// The font the HUD uses: $ZEROG_FONT, else DejaVu Sans Mono from Debian's fonts-dejavu-core.
std::string DefaultFontPath();

}  // namespace zerog::render
