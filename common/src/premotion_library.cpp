#include "dlc/premotion_library.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dlc/file_io.hpp"
#include "dlc/library_grid.hpp"
#include "dlc/robot_model.hpp"
#include "dlc_cli/atomic_file.hpp"

namespace dlc {
namespace {

constexpr const char* kChecksumKey = "checksum_fnv1a64: \"";
constexpr const char* kEntrySumKey = ", sum: \"";
constexpr const char* kEntryPrefix = "  - {";

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw LibraryError("pre-motion library " + path + ": " + what);
}

// Shortest text that reads back as the same double; YAML's spelling for the special values.
std::string num(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string yaml_quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string utc_now_iso() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string read_all(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f)
    fail(path,
         "cannot open file (build one with: dlc_library build --motions all --out DIR; see "
         "library_data/README.md)");
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// The id of an entry line, read without YAML (for error messages about a damaged line).
std::string raw_entry_id(const std::string& line) {
  const std::size_t a = line.find("id: \"");
  if (a == std::string::npos) return "?";
  const std::size_t b = line.find('"', a + 5);
  return b == std::string::npos ? line.substr(a + 5) : line.substr(a + 5, b - a - 5);
}

// Empty when the entry line's own checksum matches.
bool entry_line_ok(const std::string& line) {
  const std::size_t p = line.rfind(kEntrySumKey);
  if (p == std::string::npos) return false;
  const std::string body =
      line.substr(std::string(kEntryPrefix).size() - 1, p - (std::string(kEntryPrefix).size() - 1));
  const std::size_t h = p + std::string(kEntrySumKey).size();
  return line.size() == h + 18 && line.compare(h + 16, 2, "\"}") == 0 &&
         line.compare(h, 16, fnv1a64_hex(body.data(), body.size())) == 0;
}

// Explains a file checksum mismatch: the first damaged entry, a truncation, or an edit elsewhere.
[[noreturn]] void explain_checksum_mismatch(const std::string& path, const std::string& text,
                                            std::size_t declared_entries) {
  std::istringstream in(text);
  std::string line, last_good;
  std::size_t line_no = 0, entry_lines = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.rfind(kEntryPrefix, 0) != 0) continue;
    ++entry_lines;
    if (!entry_line_ok(line)) {
      const bool last = in.peek() == std::char_traits<char>::eof();
      fail(path, "entry '" + raw_entry_id(line) + "' (line " + std::to_string(line_no) +
                     "): checksum mismatch" +
                     (last && text.back() != '\n' ? " (file truncated)"
                                                  : " (entry edited or corrupted)"));
    }
    last_good = raw_entry_id(line);
  }
  if (entry_lines < declared_entries)
    fail(path, "file truncated: " + std::to_string(entry_lines) + " of " +
                   std::to_string(declared_entries) + " entries" +
                   (last_good.empty() ? "" : ", the last complete one is '" + last_good + "'"));
  fail(path, "checksum mismatch (file edited or corrupted outside the entries)");
}

template <typename T>
T get(const YAML::Node& n, const char* key, const std::string& path, const std::string& where) {
  const YAML::Node v = n[key];
  if (!v) fail(path, where + ": missing key '" + key + "'");
  try {
    return v.as<T>();
  } catch (const YAML::Exception&) {
    fail(path, where + ": key '" + key + "' has the wrong type");
  }
}

// Reads one entry line exactly as library_entry_line() writes it (the index is YAML, and every
// YAML reader can read it, but a line-by-line reader is much faster than a YAML parser). Any
// deviation is an error naming the entry and the line.
class EntryLineParser {
 public:
  EntryLineParser(const std::string& line, const std::string& path, std::size_t line_no)
      : s_(line), path_(path), line_no_(line_no) {}

  LibraryEntry parse() {
    if (!entry_line_ok(s_))
      fail(path_, "entry '" + raw_entry_id(s_) + "' (line " + std::to_string(line_no_) +
                      "): checksum mismatch (entry edited or corrupted)");
    LibraryEntry e;
    expect("  - {id: ");
    e.id = quoted_string();
    expect(", motion: ");
    e.motion = quoted_string();
    expect(", target: {x: ");
    e.target.x = number();
    expect(", y: ");
    e.target.y = number();
    expect(", z: ");
    e.target.z = number();
    expect(", roll: ");
    e.target.roll = number();
    expect(", pitch: ");
    e.target.pitch = number();
    expect(", yaw: ");
    e.target.yaw = number();
    if (accept(", apex: ")) e.target.apex = number();
    expect("}, d_res: [");
    for (std::size_t i = 0; i < 12; ++i) {
      if (i) expect(", ");
      e.d_res[i] = number();
      if (!std::isfinite(e.d_res[i])) bad("d_res[" + std::to_string(i) + "] is not finite");
    }
    expect("], fitness: ");
    e.fitness = number();
    expect(", feasible: ");
    e.feasible = boolean("feasible");
    expect(", violated_group: ");
    e.violated_group = static_cast<int>(integer());
    expect(", energy: ");
    e.energy = number();
    expect(", stats: {solve_ms: ");
    e.stats.solve_ms = number();
    expect(", generations: ");
    e.stats.generations = integer();
    expect(", evaluations: ");
    e.stats.evaluations = integer();
    expect(", seed: \"");
    e.stats.seed = integer();
    expect("\", attempts: ");
    e.stats.attempts = integer();
    expect(", stop_reason: ");
    e.stats.stop_reason = quoted_string();
    expect("}");
    if (accept(", sim: {landed: ")) {
      LibrarySimCheck sim;
      sim.landed = boolean("sim.landed");
      expect(", landing_error: ");
      sim.landing_error = number();
      if (!(sim.landing_error >= 0)) bad("'sim.landing_error' must be a non-negative number");
      expect("}");
      e.sim = sim;
    }
    expect(", sum: \"");
    return e;  // the rest was verified by entry_line_ok
  }

 private:
  [[noreturn]] void bad(const std::string& what) const {
    fail(path_, "entry '" + raw_entry_id(s_) + "' (line " + std::to_string(line_no_) +
                    "): malformed at column " + std::to_string(pos_ + 1) + ": " + what);
  }
  bool accept(const char* lit) {
    const std::size_t n = std::char_traits<char>::length(lit);
    if (s_.compare(pos_, n, lit) != 0) return false;
    pos_ += n;
    return true;
  }
  void expect(const char* lit) {
    if (!accept(lit)) bad(std::string("expected '") + lit + "'");
  }
  std::string quoted_string() {
    expect("\"");
    std::string out;
    while (pos_ < s_.size() && s_[pos_] != '"') {
      if (s_[pos_] == '\\' && pos_ + 1 < s_.size()) ++pos_;
      out += s_[pos_++];
    }
    expect("\"");
    return out;
  }
  bool boolean(const char* key) {
    if (accept("true")) return true;
    if (accept("false")) return false;
    bad(std::string("'") + key + "' must be true or false");
  }
  double number() {
    for (const auto& [lit, v] : {std::pair<const char*, double>{".nan", std::nan("")},
                                 {".inf", HUGE_VAL},
                                 {"-.inf", -HUGE_VAL}})
      if (accept(lit)) return v;
    double v = 0;
    const auto r = std::from_chars(s_.data() + pos_, s_.data() + s_.size(), v);
    if (r.ec != std::errc()) bad("expected a number");
    pos_ = static_cast<std::size_t>(r.ptr - s_.data());
    return v;
  }
  std::uint64_t integer() {
    std::uint64_t v = 0;
    const auto r = std::from_chars(s_.data() + pos_, s_.data() + s_.size(), v);
    if (r.ec != std::errc()) bad("expected an integer");
    pos_ = static_cast<std::size_t>(r.ptr - s_.data());
    return v;
  }

  const std::string& s_;
  const std::string& path_;
  std::size_t line_no_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string library_entry_line(const LibraryEntry& e) {
  std::string s = "{id: " + yaml_quoted(e.id) + ", motion: " + yaml_quoted(e.motion) +
                  ", target: {x: " + num(e.target.x) + ", y: " + num(e.target.y) +
                  ", z: " + num(e.target.z) + ", roll: " + num(e.target.roll) +
                  ", pitch: " + num(e.target.pitch) + ", yaw: " + num(e.target.yaw);
  if (e.target.apex) s += ", apex: " + num(*e.target.apex);
  s += "}, d_res: [";
  for (std::size_t i = 0; i < 12; ++i) s += (i ? ", " : "") + num(e.d_res[i]);
  s += "], fitness: " + num(e.fitness) + ", feasible: " + (e.feasible ? "true" : "false") +
       ", violated_group: " + std::to_string(e.violated_group) + ", energy: " + num(e.energy) +
       ", stats: {solve_ms: " + num(e.stats.solve_ms) +
       ", generations: " + std::to_string(e.stats.generations) +
       ", evaluations: " + std::to_string(e.stats.evaluations) + ", seed: \"" +
       std::to_string(e.stats.seed) + "\", attempts: " + std::to_string(e.stats.attempts) +
       ", stop_reason: " + yaml_quoted(e.stats.stop_reason) + "}";
  if (e.sim)
    s += std::string(", sim: {landed: ") + (e.sim->landed ? "true" : "false") +
         ", landing_error: " + num(e.sim->landing_error) + "}";
  return s + kEntrySumKey + fnv1a64_hex(s.data(), s.size()) + "\"}";
}

std::string PremotionLibrary::index_path(const std::string& dir) {
  return dir + "/index.yaml";
}

std::string PremotionLibrary::default_dir() {
  return default_data_dir() + "/premotion";
}

void PremotionLibrary::reindex() {
  by_id_.clear();
  by_motion_.clear();
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    by_id_[entries_[i].id] = i;
    by_motion_[entries_[i].motion].push_back(i);
  }
}

void PremotionLibrary::add(LibraryEntry entry) {
  if (by_id_.count(entry.id)) throw LibraryError("duplicate library entry '" + entry.id + "'");
  by_id_[entry.id] = entries_.size();
  by_motion_[entry.motion].push_back(entries_.size());
  entries_.push_back(std::move(entry));
}

void PremotionLibrary::put(LibraryEntry entry) {
  const auto it = by_id_.find(entry.id);
  if (it == by_id_.end()) return add(std::move(entry));
  entries_[it->second] = std::move(entry);
}

const LibraryEntry* PremotionLibrary::find(const std::string& id) const {
  const auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : &entries_[it->second];
}

std::map<std::string, std::size_t> PremotionLibrary::count_per_motion() const {
  std::map<std::string, std::size_t> out;
  for (const auto& [motion, idx] : by_motion_) out[motion] = idx.size();
  return out;
}

bool preferred_seed(const std::pair<const LibraryEntry*, double>& a,
                    const std::pair<const LibraryEntry*, double>& b) {
  auto failed = [](const LibraryEntry* e) { return e->sim && !e->sim->landed; };
  if (failed(a.first) != failed(b.first)) return failed(b.first);
  if (a.second != b.second) return a.second < b.second;
  return a.first->id < b.first->id;
}

std::vector<std::pair<const LibraryEntry*, double>> PremotionLibrary::nearest_entries(
    const std::string& motion, const Target& target, double threshold, std::size_t n) const {
  std::vector<std::pair<const LibraryEntry*, double>> out;
  const auto it = by_motion_.find(motion);
  if (it == by_motion_.end()) return out;
  for (const std::size_t i : it->second) {
    const LibraryEntry& e = entries_[i];
    if (!e.feasible) continue;
    const double d = target_distance(e.target, target);
    if (d <= threshold) out.emplace_back(&e, d);
  }
  std::sort(out.begin(), out.end(), preferred_seed);
  if (out.size() > n) out.resize(n);
  return out;
}

const LibraryEntry* PremotionLibrary::nearest(const std::string& motion, const Target& target,
                                              double threshold, double* distance) const {
  const auto best = nearest_entries(motion, target, threshold, 1);
  if (best.empty()) return nullptr;
  if (distance) *distance = best.front().second;
  return best.front().first;
}

void PremotionLibrary::save(const std::string& dir) {
  std::sort(entries_.begin(), entries_.end(),
            [](const LibraryEntry& a, const LibraryEntry& b) { return a.id < b.id; });
  reindex();
  header_.format = kLibraryFormat;
  header_.created = utc_now_iso();
  std::string body;
  body += "format: " + header_.format + "\n";
  body += "robot_model: " + yaml_quoted(header_.robot_model) + "\n";
  body += "robot_model_hash: " + yaml_quoted(header_.robot_model_hash) + "\n";
  body += "generator: " + yaml_quoted(header_.generator) + "\n";
  body += "created: " + yaml_quoted(header_.created) + "\n";
  body += "seeds: [";
  for (std::size_t i = 0; i < header_.seeds.size(); ++i)
    body += (i ? ", \"" : "\"") + std::to_string(header_.seeds[i]) + "\"";
  body += "]\n";
  body += "step: " + num(header_.step) + "  # m; angle fields use step * " +
          num(kAngleStepPerLengthStep) + " rad\n";
  body += "motions: [";
  for (std::size_t i = 0; i < header_.motions.size(); ++i)
    body += (i ? ", " : "") + yaml_quoted(header_.motions[i]);
  body += "]\n";
  body += "grid_entries: " + std::to_string(header_.grid_entries) + "\n";
  body += std::string("complete: ") + (header_.complete ? "true" : "false") + "\n";
  body += "entry_count: " + std::to_string(entries_.size()) + "\n";
  body +=
      "# d_res = [s(t1/2) x, z, pitch, s(t1) x, z, pitch, s(t2) x, z, pitch, T1, T2, T3]; "
      "sum = FNV-1a 64 of the entry up to ', sum'\n";
  if (entries_.empty()) {
    body += "entries: []\n";
  } else {
    body += "entries:\n";
    for (const LibraryEntry& e : entries_)
      body += std::string(kEntryPrefix, 4) + library_entry_line(e) + "\n";
  }
  std::string text =
      "# Pre-motion library index, written by dlc_library: do not edit (format: "
      "library_data/README.md)\n";
  text += kChecksumKey + fnv1a64_hex(body.data(), body.size()) +
          "\"  # FNV-1a 64 of every byte after this line\n";
  text += body;
  std::filesystem::create_directories(dir);
  cli::write_file_atomically(index_path(dir), text);  // fsyncs the directory too
}

PremotionLibrary PremotionLibrary::load(const std::string& dir,
                                        const std::string& expected_model_hash) {
  const std::string path = index_path(dir);
  const std::string text = read_all(path);

  // 1. The format version, read before anything else: another version may checksum differently.
  std::string format;
  {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("format:", 0) == 0) {
        format = line.substr(7);
        format.erase(0, format.find_first_not_of(" \""));
        format.erase(format.find_last_not_of(" \"\r") + 1);
        break;
      }
  }
  if (format.empty()) fail(path, "not a pre-motion library index (no 'format:' line)");
  if (format != kLibraryFormat)
    fail(path,
         "format '" + format + "' is not supported (this build reads " + kLibraryFormat + ")");

  // 2. The file checksum covers every byte after its own line.
  const std::size_t key = text.find(kChecksumKey);
  const std::size_t eol = text.find('\n', key == std::string::npos ? 0 : key);
  if (key == std::string::npos || eol == std::string::npos)
    fail(path, "no checksum line (file truncated or not written by dlc_library)");
  const std::string stored = text.substr(key + std::string(kChecksumKey).size(), 16);
  const std::size_t body_start = eol + 1;
  std::size_t declared = 0;
  {
    const std::size_t c = text.find("\nentry_count: ");
    if (c != std::string::npos) declared = std::strtoull(text.c_str() + c + 14, nullptr, 10);
  }
  if (fnv1a64_hex(text.data() + body_start, text.size() - body_start) != stored)
    explain_checksum_mismatch(path, text, declared);

  // 3. The header (YAML, everything before the entries), then the entries, one per line.
  const std::size_t entries_at = text.find("\nentries:");
  if (entries_at == std::string::npos) fail(path, "missing list 'entries'");
  YAML::Node root;
  try {
    root = YAML::Load(text.substr(0, entries_at + 1));
  } catch (const YAML::Exception& e) {
    fail(path, std::string("invalid YAML: ") + e.what());
  }
  PremotionLibrary lib;
  LibraryHeader& h = lib.header_;
  h.format = format;
  h.robot_model = get<std::string>(root, "robot_model", path, "header");
  h.robot_model_hash = get<std::string>(root, "robot_model_hash", path, "header");
  h.generator = get<std::string>(root, "generator", path, "header");
  h.created = get<std::string>(root, "created", path, "header");
  for (const std::string& s : get<std::vector<std::string>>(root, "seeds", path, "header")) {
    std::uint64_t seed = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), seed);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size())
      fail(path, "header: key 'seeds': '" + s + "' is not an unsigned 64-bit integer");
    h.seeds.push_back(seed);
  }
  h.step = get<double>(root, "step", path, "header");
  h.motions = get<std::vector<std::string>>(root, "motions", path, "header");
  h.grid_entries = get<std::size_t>(root, "grid_entries", path, "header");
  h.complete = get<bool>(root, "complete", path, "header");
  if (!expected_model_hash.empty() && h.robot_model_hash != expected_model_hash)
    fail(path, "built for robot-model hash " + h.robot_model_hash +
                   ", but the loaded robot model has hash " + expected_model_hash +
                   " (robot file changed?); rebuild it with dlc_library build");
  const std::size_t count = get<std::size_t>(root, "entry_count", path, "header");
  lib.entries_.reserve(count);
  std::size_t line_no = static_cast<std::size_t>(
      std::count(text.begin(), text.begin() + static_cast<long>(entries_at) + 1, '\n'));
  std::size_t pos = entries_at + 1;
  const std::size_t first_eol = text.find('\n', pos);
  const std::string first = text.substr(pos, first_eol - pos);
  ++line_no;
  if (first != "entries:" && first != "entries: []")
    fail(path, "line " + std::to_string(line_no) + ": expected 'entries:'");
  pos = first_eol + 1;
  std::string line;
  while (pos < text.size()) {
    const std::size_t eol = std::min(text.find('\n', pos), text.size());
    line.assign(text, pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    if (line.empty()) continue;
    if (line.rfind(kEntryPrefix, 0) != 0)
      fail(path, "line " + std::to_string(line_no) + ": expected an entry ('  - {id: ...}')");
    LibraryEntry e = EntryLineParser(line, path, line_no).parse();
    if (lib.by_id_.count(e.id)) fail(path, "entry '" + e.id + "': duplicate id");
    lib.add(std::move(e));
  }
  if (lib.entries_.size() != count)
    fail(path, "has " + std::to_string(lib.entries_.size()) + " entries, the header says " +
                   std::to_string(count));
  return lib;
}

}  // namespace dlc
