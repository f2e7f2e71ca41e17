#pragma once
// A comparator's report where it lands at the client (rule 4: nothing that
// arrives is trusted): checked, and every OMPL path in it re-scored against
// the client's own mission.
#include <optional>
#include <string>

#include "uavplan.h"
#include "uavplan/mission/mission.hpp"
#include "uavplan/planning/comparison.hpp"

namespace uavplan::dds {

struct LandedComparison {
  std::optional<planning::Comparison> comparison;  ///< nullopt: the report does not hold
  std::string side;                                ///< which side does not hold, e.g. "the bitstar baseline"
  std::string disagreement;                        ///< why
};

/// The report (code NONE) as a core Comparison beside `planned`: each side
/// the planner found no path for has none (forget_unfound_path); each path
/// is re-scored in the real world (recheck_landed), and one that does not
/// hold (sent as flyable and is not, or from elsewhere) rejects the report.
/// Informed RRT* and BIT* are left out when the comparator did not run
/// them; the sides with the margin when it reports none.
LandedComparison land_comparison(const msg::ComparisonReport& report, const mission::Mission& mission,
                                 const planning::PlanResult& planned);

}  // namespace uavplan::dds
