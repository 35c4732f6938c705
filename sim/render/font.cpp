#include "sim/render/font.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

namespace zerog::render {

std::string DefaultFontPath() {
  if (const char* f = std::getenv("ZEROG_FONT")) return f;
  return "/usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf";
}

FontAtlas::FontAtlas(const std::string& path, int pixel_height) {
  FT_Library lib = nullptr;
  if (FT_Init_FreeType(&lib) != 0) throw std::runtime_error("FreeType failed to initialise");
  FT_Face face = nullptr;
  if (FT_New_Face(lib, path.c_str(), 0, &face) != 0) {
    FT_Done_FreeType(lib);
    throw std::runtime_error(path +
                             ": cannot be read as a font (Debian: fonts-dejavu-core; or "
                             "set ZEROG_FONT to a .ttf file)");
  }
  FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(pixel_height));
  line_height_ = static_cast<int>(face->size->metrics.height >> 6);
  ascender_ = static_cast<int>(face->size->metrics.ascender >> 6);
  // Shelf packing into a 512-pixel-wide atlas, one pixel of gap.
  struct Bitmap {
    int w, h;
    std::vector<unsigned char> px;
  };
  std::vector<Bitmap> bitmaps;
  int x = 0, y = 0, shelf = 0;
  for (int c = 32; c < 127; ++c) {
    Glyph& g = glyphs_[c - 32];
    Bitmap b{0, 0, {}};
    if (FT_Load_Char(face, static_cast<FT_ULong>(c), FT_LOAD_RENDER) == 0) {
      const FT_GlyphSlot s = face->glyph;
      b.w = static_cast<int>(s->bitmap.width);
      b.h = static_cast<int>(s->bitmap.rows);
      b.px.resize(static_cast<std::size_t>(b.w) * b.h);
      for (int r = 0; r < b.h; ++r) {
        std::copy_n(s->bitmap.buffer + r * s->bitmap.pitch, b.w, b.px.begin() + r * b.w);
      }
      g.bearing_x = s->bitmap_left;
      g.bearing_y = s->bitmap_top;
      g.advance = static_cast<int>(s->advance.x >> 6);
    }
    if (x + b.w + 1 > width_) {
      x = 0;
      y += shelf + 1;
      shelf = 0;
    }
    g.x = x;
    g.y = y;
    g.w = b.w;
    g.h = b.h;
    x += b.w + 1;
    shelf = std::max(shelf, b.h);
    bitmaps.push_back(std::move(b));
  }
  height_ = y + shelf + 1;
  coverage_.assign(static_cast<std::size_t>(width_) * height_, 0);
  for (int c = 32; c < 127; ++c) {
    const Glyph& g = glyphs_[c - 32];
    const Bitmap& b = bitmaps[c - 32];
    for (int r = 0; r < b.h; ++r) {
      std::copy_n(b.px.begin() + r * b.w, b.w, coverage_.begin() + (g.y + r) * width_ + g.x);
    }
  }
  FT_Done_Face(face);
  FT_Done_FreeType(lib);
}

const FontAtlas::Glyph& FontAtlas::glyph(char c) const {
  const int i = (c < 32 || c > 126) ? '?' - 32 : c - 32;
  return glyphs_[i];
}

int FontAtlas::TextWidth(const std::string& s) const {
  int w = 0;
  for (char c : s) w += glyph(c).advance;
  return w;
}

}  // namespace zerog::render
