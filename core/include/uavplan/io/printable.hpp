#pragma once
// Text from data (obstacle ids, names, file names, GDAL's messages) made safe
// for a terminal or a log: a control character could erase an error and
// print a fake "all checks passed" (CSI), or set the clipboard (OSC 52).
#include <string>
#include <string_view>

namespace uavplan::io {

/// `text` with every C0 control, DEL, C1 control (U+0080..U+009F) and byte
/// that is not UTF-8 written as a visible escape (\x1b, \u009b); the rest,
/// printable UTF-8 included, as it is.
[[nodiscard]] std::string printable(std::string_view text);

/// Whether printable(text) == text.
[[nodiscard]] bool is_printable(std::string_view text);

}  // namespace uavplan::io
