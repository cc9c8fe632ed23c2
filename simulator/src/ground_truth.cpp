#include "dlc_sim/ground_truth.hpp"

#include <cmath>

namespace dlc::sim {

bool GroundTruth::upright(const BaseState& b) const {
  return std::abs(b.rpy[0]) < th_.upright && std::abs(b.rpy[1]) < th_.upright;
}

bool GroundTruth::standing(const BaseState& b, const ContactState& c) const {
  return upright(b) && b.pos[2] > th_.standing_height && c.feet_on_ground >= th_.min_feet &&
         !c.body_on_terrain;
}

void GroundTruth::judge(Touchdown& td, double t, const BaseState& b, const ContactState& c) const {
  td.judged = true;
  td.judged_after = t - td.t;
  td.landed = !td.body_contact && upright(b) && c.feet_on_ground >= th_.min_feet;
}

void GroundTruth::update(double t, const BaseState& base, const ContactState& contacts) {
  for (Touchdown& td : touchdowns_) {
    if (td.judged) continue;
    if (contacts.body_on_terrain) td.body_contact = true;
    if (t - td.t >= th_.settle) judge(td, t, base, contacts);
  }
  if (!contacts.robot_on_terrain) {
    if (!in_air_) {
      in_air_ = true;
      air_start_ = t;
    }
    return;
  }
  if (!in_air_) return;
  in_air_ = false;
  if (t - air_start_ < th_.min_flight) return;  // a foot lifted briefly, not a flight
  Touchdown td;
  td.t = t;
  td.flight = t - air_start_;
  td.base = base;
  td.body_contact = contacts.body_on_terrain;
  touchdowns_.push_back(td);
}

void GroundTruth::finish(double t, const BaseState& base, const ContactState& contacts) {
  for (Touchdown& td : touchdowns_)
    if (!td.judged) judge(td, t, base, contacts);
}

nlohmann::ordered_json GroundTruth::to_json(double t, const BaseState& base,
                                            const ContactState& contacts) const {
  nlohmann::ordered_json j;
  j["resets"] = 0;  // the serve mode never teleports the robot
  j["touchdowns"] = nlohmann::ordered_json::array();
  for (const Touchdown& td : touchdowns_)
    j["touchdowns"].push_back({{"t", td.t},
                               {"landed", td.landed},
                               {"base_pos", td.base.pos},
                               {"base_rpy", td.base.rpy},
                               {"flight_s", td.flight},
                               {"judged_after_s", td.judged_after},
                               {"body_contact", td.body_contact}});
  j["final"] = {{"standing", standing(base, contacts)},
                {"base_pos", base.pos},
                {"base_rpy", base.rpy},
                {"t", t},
                {"feet_on_ground", contacts.feet_on_ground},
                {"body_on_ground", contacts.body_on_terrain}};
  return j;
}

}  // namespace dlc::sim
