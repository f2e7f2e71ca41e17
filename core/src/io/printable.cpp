#include "uavplan/io/printable.hpp"

#include <cstdio>

namespace uavplan::io {

namespace {
std::string hex_escape(const char* format, unsigned value) {
  char buf[12];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

// The code point of the well-formed UTF-8 sequence at text[i] and its
// length (1-4), or length 0: a stray or overlong byte, a surrogate, past
// U+10FFFF.
std::size_t utf8_at(std::string_view text, std::size_t i, char32_t& cp) {
  const auto b = static_cast<unsigned char>(text[i]);
  const std::size_t n = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xe ? 3 : (b >> 3) == 0x1e ? 4 : 0;
  if (n == 0 || i + n > text.size()) return 0;
  cp = n == 1 ? b : n == 2 ? (b & 0x1f) : n == 3 ? (b & 0x0f) : (b & 0x07);
  for (std::size_t k = 1; k < n; ++k) {
    const auto c = static_cast<unsigned char>(text[i + k]);
    if ((c >> 6) != 0x2) return 0;
    cp = (cp << 6) | (c & 0x3f);
  }
  static constexpr char32_t kLeast[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < kLeast[n] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return 0;
  return n;
}

// Characters that change how the rest of a line reads without showing:
// bidi controls (U+202E turns "gpj.exe" into "exe.jpg", issue 28), the
// zero-width and invisible ones, and the line and paragraph separators.
bool hides(char32_t cp) {
  return cp == 0x00ad || cp == 0x061c || cp == 0x180e || (cp >= 0x200b && cp <= 0x200f) ||
         (cp >= 0x2028 && cp <= 0x202e) || (cp >= 0x2060 && cp <= 0x2069) || cp == 0xfeff;
}
}  // namespace

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto b = static_cast<unsigned char>(text[i]);
    char32_t cp = 0;
    const std::size_t n = utf8_at(text, i, cp);
    if (n == 0) {
      out += hex_escape("\\x%02x", b);
      ++i;
    } else if (cp < 0x20 || cp == 0x7f) {
      out += hex_escape("\\x%02x", b);
      ++i;
    } else if ((cp >= 0x80 && cp < 0xa0) || hides(cp)) {
      out += hex_escape("\\u%04x", static_cast<unsigned>(cp));  // C1 (U+0080..U+009F), bidi, invisible
      i += n;
    } else {
      out.append(text.substr(i, n));
      i += n;
    }
  }
  return out;
}

bool is_printable(std::string_view text) { return printable(text) == text; }

std::string without_bom(std::string text) {
  if (text.compare(0, 3, "\xef\xbb\xbf") == 0) text.erase(0, 3);
  return text;
}

}  // namespace uavplan::io
