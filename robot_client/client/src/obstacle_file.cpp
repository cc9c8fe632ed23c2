#include "dlc_client/obstacle_file.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <utility>

namespace dlc::client {

void read_obstacle_file(const std::string& path, dlc::v1::Terrain* terrain) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("obstacle file " + path + ": cannot open");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const std::exception& e) {
    throw std::runtime_error("obstacle file " + path + ": not valid JSON (" + e.what() + ")");
  }
  const nlohmann::json list = j.is_object() && j.contains("obstacles") ? j["obstacles"] : j;
  if (!list.is_array())
    throw std::runtime_error("obstacle file " + path + ": expected an array 'obstacles'");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = "obstacle file " + path + ": obstacles[" + std::to_string(i) + "]";
    const nlohmann::json& o = list[i];
    auto read = [&](const char* key) {
      if (!o.is_object() || !o.contains(key) || !o[key].is_array() || o[key].size() != 2 ||
          !o[key][0].is_number() || !o[key][1].is_number())
        throw std::runtime_error(where + ": '" + key + "' must be [min, max]");
      const double a = o[key][0].get<double>(), b = o[key][1].get<double>();
      if (!std::isfinite(a) || !std::isfinite(b) || !(a < b))
        throw std::runtime_error(where + ": '" + key + "' must be finite with min < max");
      return std::pair{a, b};
    };
    const auto [u0, u1] = read("u");
    const auto [z0, z1] = read("z");
    auto* r = terrain->add_obstacles();
    r->set_u_min(u0);
    r->set_u_max(u1);
    r->set_z_min(z0);
    r->set_z_max(z1);
  }
}

}  // namespace dlc::client
