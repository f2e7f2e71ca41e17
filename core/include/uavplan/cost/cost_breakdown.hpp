#pragma once
// The result fields of cost-model.md, with its names.
namespace uavplan::cost {

struct CostBreakdown {
  double length_m = 0;
  double J_range = 0;
  double J_safe = 0;
  double J_task = 0;
  double energy_J = 0;
  double J_energy = 0;
  double J_total = 0;
  bool feasible = false;        ///< J_safe == 0, J_task finite, collision_free
  bool collision_free = false;  ///< the exact FCL answer, never the cost terms
};

}  // namespace uavplan::cost
