#include "uavplan/world/world.hpp"

namespace uavplan::world {

void World::settle_obstacles_on_terrain() {
  for (Cylinder& c : obstacles) c.base_z = terrain.height_at(c.center.x(), c.center.y());
  for (Prism& p : prisms) p.base_z = highest_terrain_under(terrain, p.footprint);
}

}  // namespace uavplan::world
