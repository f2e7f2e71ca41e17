#include "yaml_reader.hpp"

#include <yaml-cpp/eventhandler.h>

#include "uavplan/mission/limits.hpp"

namespace uavplan::mission::reading {

namespace {

// Counts the values of a YAML text as the parser meets them, before
// yaml-cpp builds any node: memory grows with the node count (a few hundred
// bytes each), so a text is refused before it is built (issue 18).
class NodeBudget final : public YAML::EventHandler {
 public:
  struct Exceeded {
    YAML::Mark mark;
  };
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { count(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { count(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override { count(m); }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    count(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    count(m);
  }
  void OnMapEnd() override {}

 private:
  void count(const YAML::Mark& m) {
    if (++nodes_ > limits::kMaxYamlNodes) throw Exceeded{m};
  }
  std::size_t nodes_ = 0;
};

}  // namespace

void check_node_budget(const std::string& yaml_text, const std::string& origin) {
  std::istringstream in(yaml_text);
  YAML::Parser parser(in);
  NodeBudget budget;
  try {
    while (parser.HandleNextDocument(budget)) {
    }
  } catch (const NodeBudget::Exceeded& e) {
    throw MissionError(origin + ":" + std::to_string(e.mark.line + 1) + ": more than " +
                       std::to_string(limits::kMaxYamlNodes) +
                       " YAML values in one mission; give large obstacle sets as a file in obstacles_from "
                       "(CSV, GeoPackage, KML, GeoJSON)");
  }
}

std::vector<std::pair<YAML::Node, std::string>> geodata_sources(const Context& c, const YAML::Node& root,
                                                                const std::string& key) {
  const YAML::Node from = root[key];
  std::vector<std::pair<YAML::Node, std::string>> sources;
  if (!from) return sources;
  if (!c.geo) c.r.fail(from, key, "needs a geodetic mission (or area.origin)");
  if (from.IsSequence())
    for (std::size_t i = 0; i < from.size(); ++i) sources.emplace_back(from[i], key + "[" + std::to_string(i) + "]");
  else
    sources.emplace_back(from, key);
  return sources;
}

}  // namespace uavplan::mission::reading
