#include "dlc_client/obstacle_file.hpp"

#include "dlc_types/obstacle_file.hpp"

namespace dlc::client {

void read_obstacle_file(const std::string& path, dlc::v1::Terrain* terrain) {
  for (const types::Rectangle& r : types::read_obstacle_file(path)) {
    auto* o = terrain->add_obstacles();
    o->set_u_min(r.u_min);
    o->set_u_max(r.u_max);
    o->set_z_min(r.z_min);
    o->set_z_max(r.z_max);
  }
}

}  // namespace dlc::client
