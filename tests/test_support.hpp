#pragma once
// Shared helpers of the planner-core tests: the shipped data loaded once per test process, a cache
// of planned jumps, temporary directories and running the command-line tools.
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "dlc/planner.hpp"

namespace dlc_test {

inline const dlc::PlannerContext& context() {
  static const dlc::PlannerContext ctx = dlc::PlannerContext::load(dlc::default_data_dir());
  return ctx;
}

inline dlc::optim::ThreadPool& pool() {
  static dlc::optim::ThreadPool p(2);
  return p;
}

// One plan per motion at its default target with seed 1, computed once per process.
inline const dlc::Plan& default_plan(const std::string& motion) {
  static std::map<std::string, std::unique_ptr<dlc::Plan>> cache;
  auto& slot = cache[motion];
  if (!slot) {
    const dlc::PlannerContext& ctx = context();
    dlc::PlannerParameters params;
    params.seed = 1;
    slot = std::make_unique<dlc::Plan>(
        dlc::plan_jump(ctx, motion, ctx.catalogue.get(motion).default_target, params, &pool()));
  }
  return *slot;
}

// A fresh, empty directory under the system temp dir; removed when the object dies.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    static std::atomic<int> counter{0};
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path_ = std::filesystem::temp_directory_path() /
            ("dlc_test_" + tag + "_" + std::to_string(::getpid()) + "_" +
             std::to_string(counter++) + "_" + std::to_string(stamp));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The message of the exception f throws; empty when it throws none.
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

inline std::string read_text(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}

struct ToolRun {
  int exit_code = -1;
  std::string out, err;
};

// Runs DLC_BIN_DIR/<tool> <args> with stdout and stderr captured into files of dir.
inline ToolRun run_tool(const TempDir& dir, const std::string& tool, const std::string& args) {
  static std::atomic<int> counter{0};
  const int k = counter++;
  const std::string out = dir.file("stdout_" + std::to_string(k) + ".txt");
  const std::string err = dir.file("stderr_" + std::to_string(k) + ".txt");
  const std::string cmd = std::string("'") + DLC_BIN_DIR + "/" + tool + "' " + args + " >'" + out +
                          "' 2>'" + err + "' </dev/null";
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.exit_code = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

}  // namespace dlc_test
