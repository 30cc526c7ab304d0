// A 5 x 7 pixel bitmap font for the text of the PNG pictures (client/picture.h):
// digits, the capital letters (small letters are drawn as capitals) and the
// punctuation of titles and legends. Drawn by hand for this project.
//
// Thread safety: immutable data.
#ifndef RELAYPLAN_CLIENT_PICTURE_FONT_H_
#define RELAYPLAN_CLIENT_PICTURE_FONT_H_

#include <array>
#include <cstdint>

namespace relayplan::client {

inline constexpr int kGlyphWidth = 5;
inline constexpr int kGlyphHeight = 7;
inline constexpr int kGlyphAdvance = kGlyphWidth + 1;  // one blank column between glyphs

// Row r (0 = top) of the glyph of `c`: bit (kGlyphWidth - 1 - x) is pixel x.
// A character without a glyph gets an open box; a space is blank.
[[nodiscard]] std::array<uint8_t, kGlyphHeight> Glyph(char c);

}  // namespace relayplan::client

#endif  // RELAYPLAN_CLIENT_PICTURE_FONT_H_
