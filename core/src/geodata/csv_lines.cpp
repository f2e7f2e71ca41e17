#include "csv_lines.hpp"

#include <fstream>

namespace uavplan::geodata {

std::vector<std::size_t> csv_record_lines(const std::string& path, std::size_t max_records) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::size_t> starts;
  bool header = true, quoted = false;
  std::size_t line = 0;
  for (std::string text; starts.size() < max_records && std::getline(in, text);) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    // An empty line outside quotes is no record to GDAL (it skips it).
    if (!quoted && text.empty()) continue;
    if (!quoted) {
      if (header)
        header = false;
      else
        starts.push_back(line);
    }
    for (char ch : text)
      if (ch == '"') quoted = !quoted;  // "" inside a quoted cell toggles twice
  }
  return starts;
}

}  // namespace uavplan::geodata
