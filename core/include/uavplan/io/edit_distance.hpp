#pragma once
// How far apart two names are, for "did you mean" in messages (a command,
// an ArduCopter parameter).
#include <cstddef>
#include <string>

namespace uavplan::io {

/// Levenshtein distance: how many single-character edits make `a` into `b`.
/// For names of a few dozen characters (time and memory grow with both).
[[nodiscard]] std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace uavplan::io
