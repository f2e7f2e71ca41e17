#include <filesystem>
#include <fstream>

#include "uavplan/mission/mission_loader.hpp"

namespace uavplan::mission {

std::string read_regular_file(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw MissionError(path + ": no such file");
  // A FIFO or a device would block or never end: only regular files.
  if (!std::filesystem::is_regular_file(status)) throw MissionError(path + ": not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw MissionError(path + ": cannot be read");
  if (size > max_bytes)
    throw MissionError(path + ": is " + std::to_string(size >> 20) + " MiB; expected at most " +
                       std::to_string(max_bytes >> 20) + " MiB");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MissionError(path + ": cannot be opened");
  std::string text(size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (!in) throw MissionError(path + ": cannot be read");
  return text;
}

}  // namespace uavplan::mission
