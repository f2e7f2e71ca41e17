#pragma once
// A vertical cylinder obstacle: a tree, pole or mast (cost-model.md section 2).
#include <string>

#include "uavplan/geometry/vec.hpp"

namespace uavplan::world {

struct Cylinder {
  std::string id;
  Vec2 center;          ///< ground centre C_k, ENU metres
  double radius = 0;    ///< r_k
  double height = 0;    ///< h_k above the terrain at the centre
  double severity = 1;  ///< s_k
  double base_z = 0;    ///< T(C_k), filled in when the world is built

  [[nodiscard]] double top_z() const { return base_z + height; }
};

}  // namespace uavplan::world
