#pragma once
// JSON-lines checkpoint of finished runs, so an interrupted benchmark can be resumed. The first
// line stamps the benchmark seed (targets and planner seeds derive from it, so runs made with
// another seed are not the same runs); every further line is one RunRecord, appended and flushed
// as soon as the run finishes.
#include <cstdint>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "dlc_cli/atomic_file.hpp"
#include "run_record.hpp"

namespace dlc::bench {

constexpr const char* kCheckpointSchema = "dlc.bench.checkpoint/1";

// The checkpoint belongs to another benchmark (not ours, or another seed): a usage error.
struct CheckpointMismatch : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Checkpoint {
 public:
  // Starts an empty checkpoint, replacing any earlier one.
  static Checkpoint start_fresh(const std::string& path, std::uint64_t seed) {
    cli::write_file_atomically(path, header_line(seed));
    return Checkpoint(path, {});
  }

  // Keeps the finished runs of an existing checkpoint (a fresh one if there is none). A torn last
  // line from a killed write is dropped and the file rewritten cleanly, so later appends never
  // land behind garbage. Throws CheckpointMismatch if it was made with another seed.
  static Checkpoint resume(const std::string& path, std::uint64_t seed) {
    std::ifstream in(path);
    if (!in) {
      std::cerr << "dlc_bench: no checkpoint at " << path << ", starting fresh\n";
      return start_fresh(path, seed);
    }
    std::map<RunKey, RunRecord> done = read_records(in, path, seed);
    std::string text = header_line(seed);
    for (const auto& [key, record] : done) text += to_json(record).dump() + "\n";
    cli::write_file_atomically(path, text);
    return Checkpoint(path, std::move(done));
  }

  const RunRecord* find(const RunKey& key) const {
    const auto it = done_.find(key);
    return it == done_.end() ? nullptr : &it->second;
  }

  std::size_t size() const { return done_.size(); }

  // Flushed per line: a kill loses at most the run in progress.
  void append(const RunRecord& record) {
    out_ << to_json(record).dump() << "\n";
    out_.flush();
    if (!out_) throw std::runtime_error("cannot append to checkpoint " + path_);
    done_[record.key] = record;
  }

 private:
  Checkpoint(std::string path, std::map<RunKey, RunRecord> done)
      : path_(std::move(path)), out_(path_, std::ios::app), done_(std::move(done)) {
    if (!out_) throw std::runtime_error("cannot open checkpoint " + path_);
  }

  static std::string header_line(std::uint64_t seed) {
    nlohmann::ordered_json h;
    h["schema"] = kCheckpointSchema;
    h["seed"] = std::to_string(seed);
    return h.dump() + "\n";
  }

  static std::map<RunKey, RunRecord> read_records(std::istream& in, const std::string& path,
                                                  std::uint64_t seed) {
    std::string line;
    if (!std::getline(in, line)) return {};  // empty file: nothing finished yet
    check_header(line, path, seed);
    std::map<RunKey, RunRecord> done;
    std::size_t line_no = 1;
    while (std::getline(in, line)) {
      ++line_no;
      if (line.empty()) continue;
      try {
        const RunRecord r = run_record_from_json(nlohmann::json::parse(line));
        done[r.key] = r;
      } catch (const nlohmann::json::exception&) {
        std::cerr << "dlc_bench: " << path << ":" << line_no
                  << ": unreadable checkpoint line dropped (interrupted write?)\n";
      }
    }
    return done;
  }

  static void check_header(const std::string& line, const std::string& path, std::uint64_t seed) {
    std::string schema, stamped_seed;
    try {
      const auto h = nlohmann::json::parse(line);
      schema = h.at("schema").get<std::string>();
      stamped_seed = h.at("seed").get<std::string>();
    } catch (const nlohmann::json::exception&) {
      // left empty: reported as "not a checkpoint" below
    }
    if (schema != kCheckpointSchema)
      throw CheckpointMismatch(path + " is not a dlc_bench checkpoint");
    if (stamped_seed != std::to_string(seed))
      throw CheckpointMismatch(path + " was made with --seed " + stamped_seed +
                               "; resume with that seed or run without --resume");
  }

  std::string path_;
  std::ofstream out_;
  std::map<RunKey, RunRecord> done_;
};

}  // namespace dlc::bench
