#pragma once
// What really happened to the simulated robot of `dlc_sim serve` (DIR/truth.json): its touchdowns
// after a flight and whether each one landed, and how it ended. Ground truth from the physics,
// which the robot program never sees.
#include <nlohmann/json.hpp>
#include <vector>

#include "dlc_sim/mujoco_robot.hpp"

namespace dlc::sim {

struct TruthThresholds {
  double min_flight = 0.03;       // s with no part of the robot on the terrain before a touchdown
  double settle = 1.0;            // s after a touchdown when it is judged
  double upright = 0.5;           // rad, largest |roll| and |pitch| of an upright trunk
  double standing_height = 0.18;  // m, trunk origin above z = 0 (stand ≈ 0.28, lying ≈ 0.03)
  int min_feet = 3;               // feet on the terrain to be "on its feet"
};

struct Touchdown {
  double t = 0;             // s, the first contact after the flight
  double flight = 0;        // s the flight lasted
  BaseState base;           // at touchdown
  bool judged = false;      // settle seconds have passed (or the run ended: judged_after < settle)
  double judged_after = 0;  // s after touchdown when it was judged
  bool body_contact = false;  // the trunk touched the terrain from touchdown to the judgement
  bool landed = false;        // upright, on its feet and no trunk contact when judged
};

class GroundTruth {
 public:
  explicit GroundTruth(TruthThresholds thresholds = {}) : th_(thresholds) {}
  // Once per physics step, after it.
  void update(double t, const BaseState& base, const ContactState& contacts);
  // Judges the touchdowns still waiting (at the end of a run).
  void finish(double t, const BaseState& base, const ContactState& contacts);

  const std::vector<Touchdown>& touchdowns() const { return touchdowns_; }
  bool upright(const BaseState& base) const;
  // Trunk upright and at standing height, on its feet, trunk off the terrain.
  bool standing(const BaseState& base, const ContactState& contacts) const;
  // {"resets": 0, "touchdowns": [...], "final": {...}} (truth.json without its extra keys).
  nlohmann::ordered_json to_json(double t, const BaseState& base,
                                 const ContactState& contacts) const;

 private:
  void judge(Touchdown& td, double t, const BaseState& base, const ContactState& contacts) const;
  TruthThresholds th_;
  bool in_air_ = false;
  double air_start_ = 0;
  std::vector<Touchdown> touchdowns_;
};

}  // namespace dlc::sim
