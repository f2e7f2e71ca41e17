#include "uavplan/io/json_reader.hpp"

#include <set>
#include <stdexcept>
#include <vector>

#include "uavplan/io/printable.hpp"
#include "uavplan/mission/limits.hpp"

namespace uavplan::io {

namespace {

// Thrown from inside the parser's callback, caught in parse_json: carries
// the message that names the key.
struct Refused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace

nlohmann::json parse_json(const std::string& file, const std::string& text) {
  using Event = nlohmann::json::parse_event_t;
  struct Object {
    std::set<std::string> keys;
    std::string key;  // the member being read
  };
  std::vector<Object> open;  // the objects being read, outermost first
  std::size_t nodes = 0;
  const auto key_path = [&](std::size_t objects) {
    std::string p;
    for (std::size_t i = 0; i < objects; ++i) p += (p.empty() ? "" : ".") + open[i].key;
    return p.empty() ? std::string("(top level)") : p;
  };
  auto callback = [&](int depth, Event event, nlohmann::json& parsed) {
    if (depth > static_cast<int>(mission::limits::kMaxJsonDepth))
      throw Refused(key_path(open.size()) + ": nested more than " + std::to_string(mission::limits::kMaxJsonDepth) +
                    " deep");
    if (++nodes > mission::limits::kMaxJsonNodes)
      throw Refused("more than " + std::to_string(mission::limits::kMaxJsonNodes) + " values");
    if (event == Event::object_start) open.emplace_back();
    if (event == Event::object_end && !open.empty()) open.pop_back();
    if (event == Event::key && !open.empty()) {
      open.back().key = printable(parsed.get<std::string>());
      if (!open.back().keys.insert(parsed.get<std::string>()).second)
        throw Refused(key_path(open.size()) + ": the key is given twice in one object");
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, callback);
  } catch (const Refused& e) {
    throw std::runtime_error(file + ": " + e.what());
  } catch (const nlohmann::json::exception& e) {
    // nlohmann's text says where ("at line 3, column 7") and what it expected.
    std::string why = e.what();
    if (const auto close = why.find("] "); why.rfind("[json.exception", 0) == 0 && close != std::string::npos)
      why = why.substr(close + 2);
    throw std::runtime_error(file + ": not valid JSON: " + printable(why));
  }
}

std::string string_member(const nlohmann::json& object, const std::string& key, const std::string& fallback,
                          const std::string& file, const std::string& where) {
  if (!object.is_object()) return fallback;
  const auto it = object.find(key);
  if (it == object.end()) return fallback;
  if (!it->is_string())
    throw std::runtime_error(file + ": " + (where.empty() ? "" : where + ".") + key + ": expected a string, got " +
                             std::string(it->type_name()));
  return it->get<std::string>();
}

}  // namespace uavplan::io
