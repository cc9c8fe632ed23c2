#pragma once
// dlc_plan --sequence FILE: several jumps in a row (the paper's continuous jumps). Each jump is
// planned in its own frame, which starts where the previous jump landed: the robot is taken to
// settle into its stand pose at the landing spot, on the landing ground, before the next jump
// (the landing controller's job); the landing velocity is not carried over. Writes one plan file
// per jump and sequence.json with each plan's world offset and start time.
//
// Sequence file (JSON):
//   {"settle_time": 1.0,
//    "jumps": [{"motion": "front_jump", "x": 0.4},
//              {"motion": "front_jump", "x": 0.5, "z": 0.3},
//              {"motion": "desk_jump", "ground_land": 0.2, "edge": 0.35}]}
// Each jump takes the fields of the command line (x, y, z, roll, pitch, yaw, apex, heading,
// ground_land, edge, obstacles: [{u, z}], seed), relative to its own start.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dlc/plan_file.hpp"
#include "dlc/planner.hpp"
#include "dlc/request_fields.hpp"
#include "dlc/terrain.hpp"
#include "dlc_cli/atomic_file.hpp"
#include "dlc_types/json_file.hpp"
#include "dlc_types/obstacle_file.hpp"

namespace dlc::plan_tool {

struct SequenceJump {
  std::string motion;
  RequestFields fields;
  std::optional<std::uint64_t> seed;
};

struct Sequence {
  double settle_time = 1.0;  // s between a touchdown and the next jump's start
  std::vector<SequenceJump> jumps;
};

// Throws std::runtime_error naming the file and the jump.
inline Sequence load_sequence(const std::string& path) {
  const nlohmann::json j = types::read_json_file(path, "sequence file");
  if (!j.is_object() || !j.contains("jumps") || !j["jumps"].is_array() || j["jumps"].empty())
    throw std::runtime_error("sequence file " + path + ": expected a non-empty array 'jumps'");
  Sequence s;
  if (j.contains("settle_time")) {
    if (!j["settle_time"].is_number() || !(j["settle_time"].get<double>() >= 0) ||
        !(j["settle_time"].get<double>() < 60))
      throw std::runtime_error("sequence file " + path + ": 'settle_time' must be in [0, 60) s");
    s.settle_time = j["settle_time"].get<double>();
  }
  for (std::size_t i = 0; i < j["jumps"].size(); ++i) {
    const nlohmann::json& o = j["jumps"][i];
    const std::string where = "sequence file " + path + ": jumps[" + std::to_string(i) + "]";
    if (!o.is_object() || !o.contains("motion") || !o["motion"].is_string())
      throw std::runtime_error(where + ": needs a 'motion' name");
    SequenceJump jump;
    jump.motion = o["motion"].get<std::string>();
    auto number = [&](const char* key) -> std::optional<double> {
      if (!o.contains(key)) return std::nullopt;
      if (!o[key].is_number() || !std::isfinite(o[key].get<double>()))
        throw std::runtime_error(where + ": '" + key + "' must be a finite number");
      return o[key].get<double>();
    };
    for (const auto& item : o.items()) {
      static const char* kKeys[] = {"motion", "x",         "y",    "z",       "roll",
                                    "pitch",  "yaw",       "apex", "heading", "ground_land",
                                    "edge",   "obstacles", "seed"};
      bool known = false;
      for (const char* k : kKeys) known |= item.key() == k;
      if (!known) throw std::runtime_error(where + ": unknown key '" + item.key() + "'");
    }
    RequestFields& f = jump.fields;
    f.target.x = number("x"), f.target.y = number("y"), f.target.z = number("z"),
    f.target.roll = number("roll");
    f.target.pitch = number("pitch"), f.target.yaw = number("yaw"), f.target.apex = number("apex");
    f.heading = number("heading"), f.ground_land = number("ground_land");
    f.edge = number("edge");
    if (o.contains("obstacles")) {
      if (!o["obstacles"].is_array())
        throw std::runtime_error(where + ": 'obstacles' must be an array of {u, z}");
      f.obstacles = types::obstacles_from_json(o["obstacles"], where);
    }
    if (o.contains("seed")) {
      if (!o["seed"].is_number_unsigned()) throw std::runtime_error(where + ": bad 'seed'");
      jump.seed = o["seed"].get<std::uint64_t>();
    }
    s.jumps.push_back(jump);
  }
  return s;
}

// Plans the sequence; every request is validated before anything is planned. Returns the exit
// code: 0 all feasible, 3 some jump only best effort, 2 bad input, 1 internal error.
inline int run_sequence(const PlannerContext& ctx, PlannerParameters params,
                        optim::ThreadPool& pool, const std::string& path,
                        const std::string& out_dir, double dt, std::optional<double> deadline_ms) {
  Sequence seq;
  std::vector<JumpRequest> requests;
  try {
    seq = load_sequence(path);
    for (std::size_t i = 0; i < seq.jumps.size(); ++i) {
      const SequenceJump& j = seq.jumps[i];
      if (!ctx.catalogue.contains(j.motion)) ctx.catalogue.get(j.motion);  // throws, names known
      JumpRequest r;
      if (std::string e = build_request(ctx.model, ctx.catalogue.get(j.motion), j.fields, &r);
          !e.empty())
        throw std::runtime_error("jump " + std::to_string(i + 1) + " (" + j.motion + "): " + e);
      requests.push_back(r);
    }
  } catch (const std::exception& e) {
    std::cerr << "dlc_plan: " << e.what() << "\n";
    return 2;
  }
  nlohmann::ordered_json chain;
  chain["schema"] = "dlc.sequence/1";
  chain["settle_time"] = seq.settle_time;
  chain["jumps"] = nlohmann::ordered_json::array();
  double ox = 0, oy = 0, oz = 0, start = 0;  // world offset of the current jump's frame
  bool all_feasible = true;
  const std::uint64_t base_seed = params.seed;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const SequenceJump& j = seq.jumps[i];
    params.seed = j.seed.value_or(base_seed + i);
    if (deadline_ms)
      params.de.deadline = std::chrono::steady_clock::now() +
                           std::chrono::microseconds(static_cast<long long>(*deadline_ms * 1000));
    const Plan plan = plan_jump(ctx, j.motion, requests[i], params, &pool);
    all_feasible &= plan.feasible;
    char name[64];
    std::snprintf(name, sizeof name, "jump_%02zu_%s.json", i + 1, j.motion.c_str());
    const Target& t = plan.target;
    if (!out_dir.empty()) {
      try {
        write_json_file(out_dir + "/" + name, plan_to_json(ctx.model, plan, dt));
      } catch (const std::exception& e) {
        std::cerr << "dlc_plan: " << e.what() << "\n";
        return 1;
      }
    }
    const double touchdown = plan.profile.t3;
    std::printf(
        "jump %zu  %-18s %s  solve %.1f ms  start (%.3f, %.3f, %.3f) m at %.3f s, "
        "touchdown at %.3f s\n",
        i + 1, j.motion.c_str(), plan.feasible ? "feasible" : "INFEASIBLE", plan.stats.solve_ms, ox,
        oy, oz, start, start + touchdown);
    chain["jumps"].push_back({{"plan", name},
                              {"motion", j.motion},
                              {"feasible", plan.feasible},
                              {"world_offset", {ox, oy, oz}},
                              {"start_time", start},
                              {"touchdown_time", start + touchdown}});
    // The next jump starts standing where this one landed, on its landing ground.
    ox += t.x;
    oy += t.y;
    oz += plan.setup.terrain.ground_land;
    start += touchdown + seq.settle_time;
  }
  chain["end_position"] = {ox, oy, oz};
  if (!out_dir.empty()) {
    try {
      cli::write_file_atomically(out_dir + "/sequence.json", chain.dump(1) + "\n");
      std::printf("sequence file   %s/sequence.json\n", out_dir.c_str());
    } catch (const std::exception& e) {
      std::cerr << "dlc_plan: " << e.what() << "\n";
      return 1;
    }
  }
  return all_feasible ? 0 : 3;
}

}  // namespace dlc::plan_tool
