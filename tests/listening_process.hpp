#pragma once
// A program of the build as a child process that listens on a loopback port: started with
// "--port 0" among its arguments, the port read from its "listening on 127.0.0.1:PORT" line (on
// stdout or stderr). Killed when the object dies, unless stopped before.
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cstdint>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "test_support.hpp"

namespace dlc_test {

class ListeningProcess {
 public:
  ListeningProcess(const TempDir& dir, const std::string& tag, const std::string& program,
                   std::vector<std::string> args)
      : out_(dir.file(tag + "_stdout.txt")), err_(dir.file(tag + "_stderr.txt")) {
    const std::string tool = std::string(DLC_BIN_DIR) + "/" + program;
    std::vector<std::string> argv{tool};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> c;
    c.reserve(argv.size() + 1);
    for (std::string& a : argv) c.push_back(a.data());
    c.push_back(nullptr);
    pid_ = ::fork();
    REQUIRE(pid_ >= 0);
    if (pid_ == 0) {
      // Only async-signal-safe calls between fork and exec (the test process has threads). The
      // child gets SIGTERM when the test process dies, so a crashed test leaves nothing behind.
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      const int o = ::open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (o < 0 || e < 0) std::_Exit(126);
      ::dup2(o, 1);
      ::dup2(e, 2);
      ::execv(tool.c_str(), c.data());
      std::_Exit(127);
    }
    const std::regex listening("listening on 127\\.0\\.0\\.1:(\\d+)");
    const auto t0 = std::chrono::steady_clock::now();
    while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20)) {
      std::smatch m;
      const std::string text = read_text(out_) + read_text(err_);
      if (std::regex_search(text, m, listening)) {
        port_ = static_cast<std::uint16_t>(std::stoi(m[1]));
        return;
      }
      if (!alive()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    FAIL(program << " did not start: " << read_text(err_));
  }
  ~ListeningProcess() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  ListeningProcess(const ListeningProcess&) = delete;
  ListeningProcess& operator=(const ListeningProcess&) = delete;

  std::uint16_t port() const { return port_; }
  bool alive() {
    if (reaped_) return false;
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      reaped_ = true;
      exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    return !reaped_;
  }
  // SIGTERM, then its exit code (-1: killed by a signal or still running after 20 s).
  int terminate() {
    if (!reaped_) ::kill(pid_, SIGTERM);
    return wait(20);
  }
  int wait(double seconds) {
    const auto t0 = std::chrono::steady_clock::now();
    while (alive() &&
           std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(seconds))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return reaped_ ? exit_code_ : -1;
  }
  std::string out() const { return read_text(out_); }
  std::string err() const { return read_text(err_); }

 private:
  std::string out_, err_;
  pid_t pid_ = -1;
  std::uint16_t port_ = 0;
  bool reaped_ = false;
  int exit_code_ = -1;
};

}  // namespace dlc_test
