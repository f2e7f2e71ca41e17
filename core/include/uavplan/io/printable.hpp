#pragma once
// Text from data (obstacle ids, names, file names, GDAL's messages) made safe
// for a terminal or a log: a control character could erase an error and
// print a fake "all checks passed" (CSI), or set the clipboard (OSC 52).
#include <string>
#include <string_view>

namespace uavplan::io {

/// `text` with every C0 control, DEL, C1 control (U+0080..U+009F), bidi
/// control (U+202A..U+202E, U+2066..U+2069, U+200E/F, U+061C), zero-width
/// or invisible character (U+200B..U+200D, U+2060..U+2064, U+FEFF, U+00AD,
/// U+180E), line or paragraph separator and byte that is not UTF-8 written
/// as a visible escape (\x1b, \u009b, \u202e); the rest, printable UTF-8
/// included, as it is.
[[nodiscard]] std::string printable(std::string_view text);

/// Whether printable(text) == text.
[[nodiscard]] bool is_printable(std::string_view text);

/// `text` without a UTF-8 byte-order mark at its start: spreadsheets and
/// Windows editors write one before CSV, JSON and plain text alike.
[[nodiscard]] std::string without_bom(std::string text);

}  // namespace uavplan::io
