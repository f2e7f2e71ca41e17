#pragma once
// JSON from a file the user gave (result.json, a QGroundControl .plan): every
// error names the file and the key, a key given twice in one object is an
// error rather than the last one silently winning, and depth and node count
// are bounded (limits.hpp) so that no file can exhaust the stack or memory.
#include <nlohmann/json.hpp>
#include <string>

namespace uavplan::io {

/// `text`, read from `file`, as JSON; throws std::runtime_error naming the
/// file (and the key) on bad syntax, a duplicate key, or too deep or too
/// large a document.
[[nodiscard]] nlohmann::json parse_json(const std::string& file, const std::string& text);

/// `object[key]` as a string, `fallback` when absent (or `object` is no
/// object); throws naming the file and `where.key` when it is not a string.
[[nodiscard]] std::string string_member(const nlohmann::json& object, const std::string& key,
                                        const std::string& fallback, const std::string& file,
                                        const std::string& where = "");

}  // namespace uavplan::io
