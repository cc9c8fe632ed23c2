#pragma once
// The pre-motion library (paper section IV-A): solved jumps D_res* on a grid of targets per motion,
// used to warm-start the online search. Stored as one YAML index, <dir>/index.yaml, format
// dlc.library/1 (specified in library_data/README.md): a header with provenance (robot-model
// hash, generator version, seeds, creation time, grid step) and one line per entry, each line with
// its own checksum and the whole file with another, so a truncated or hand-edited file is an error
// naming the file and the entry. Writes are atomic (temp file, fsync, rename).
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dlc/motion.hpp"

namespace dlc {

constexpr const char* kLibraryFormat = "dlc.library/1";
// Bump when the way entries are solved changes (planner parameters, seeding, attempts): a resumed
// build refuses a library made by another generator.
constexpr const char* kLibraryGenerator = "dlc_library/1 (PlannerParameters defaults, 3 attempts)";

// Any problem with a library file: the message names the file and, where it applies, the entry.
struct LibraryError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct LibraryEntryStats {
  double solve_ms = 0;  // of the attempt kept
  std::size_t generations = 0;
  std::size_t evaluations = 0;
  std::uint64_t seed = 0;    // planner seed of the attempt kept
  std::size_t attempts = 1;  // planner runs made (a failed attempt is retried with another seed)
  std::string stop_reason;
};

// The entry's plan run in the simulator with the robot's controller (dlc_library check --sim).
struct LibrarySimCheck {
  bool landed = false;
  double landing_error = 0;  // m, horizontal, trunk vs target at touchdown
};

struct LibraryEntry {
  std::string id;  // library_entry_id(motion, target)
  std::string motion;
  Target target;
  std::array<double, 12> d_res{};  // JumpWaypoints::to_array(): s(t1/2), s(t1), s(t2), T1..T3
  double fitness = 0;
  bool feasible = false;
  int violated_group = 0;
  double energy = 0;  // J
  LibraryEntryStats stats;
  std::optional<LibrarySimCheck> sim;  // absent until checked in the simulator
};

struct LibraryHeader {
  std::string format = kLibraryFormat;
  std::string robot_model;       // name
  std::string robot_model_hash;  // RobotModel::hash() the entries were solved with
  std::string generator = kLibraryGenerator;
  std::string created;               // UTC, ISO 8601; of the last write
  std::vector<std::uint64_t> seeds;  // build seeds (a merge of builds may list several)
  double step = 0.05;                // length step of the grid (m)
  std::vector<std::string> motions;  // motions whose grids were built
  std::size_t grid_entries = 0;      // grid size over those motions (all shards)
  bool complete = false;             // every grid entry present
};

class PremotionLibrary {
 public:
  PremotionLibrary() = default;
  explicit PremotionLibrary(LibraryHeader header) : header_(std::move(header)) {}

  // Loads dir/index.yaml. Throws LibraryError naming the file (and entry) on: missing or
  // unreadable file, wrong format version, file or entry checksum mismatch (truncated or edited),
  // entry count different from the header's, malformed entry, duplicate id, and, when
  // expected_model_hash is not empty, a robot-model hash different from it.
  static PremotionLibrary load(const std::string& dir, const std::string& expected_model_hash);
  // Writes dir/index.yaml atomically (creating dir); entries sorted by id, created = now.
  void save(const std::string& dir);

  static std::string index_path(const std::string& dir);
  // The shipped library: <library_data>/premotion.
  static std::string default_dir();

  const LibraryHeader& header() const { return header_; }
  LibraryHeader& header() { return header_; }
  const std::vector<LibraryEntry>& entries() const { return entries_; }
  std::size_t size() const { return entries_.size(); }

  // Adds an entry; throws LibraryError on a duplicate id.
  void add(LibraryEntry entry);
  // Replaces the entry of the same id, or adds it.
  void put(LibraryEntry entry);
  const LibraryEntry* find(const std::string& id) const;
  // Entries per motion.
  std::map<std::string, std::size_t> count_per_motion() const;

  // The feasible entry of the motion whose target is nearest to target (target_distance), if its
  // distance is <= threshold; nullptr otherwise. distance receives the distance when found.
  // Entries whose plan did not land in the simulator serve only when no other is within reach.
  const LibraryEntry* nearest(const std::string& motion, const Target& target, double threshold,
                              double* distance = nullptr) const;
  // Up to n feasible entries within the threshold in that order of preference (the entries not
  // known to fail in the simulator by distance, then the others by distance), with their
  // distances.
  std::vector<std::pair<const LibraryEntry*, double>> nearest_entries(const std::string& motion,
                                                                      const Target& target,
                                                                      double threshold,
                                                                      std::size_t n) const;

 private:
  void reindex();
  LibraryHeader header_;
  std::vector<LibraryEntry> entries_;
  std::map<std::string, std::size_t> by_id_;
  std::map<std::string, std::vector<std::size_t>> by_motion_;
};

// The warm start's order of preference between two candidate entries (entry, target distance):
// entries not known to fail in the simulator first, then the nearer, then by id (so the order does
// not depend on the index's order).
bool preferred_seed(const std::pair<const LibraryEntry*, double>& a,
                    const std::pair<const LibraryEntry*, double>& b);

// One entry as its index line (without the leading "  - "), checksum included; exposed for tests.
std::string library_entry_line(const LibraryEntry& entry);

}  // namespace dlc
