#include "dlc_cli/output_paths.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace dlc::cli {
namespace {

namespace fs = std::filesystem;

// Empty when a file can be created in dir, otherwise the system's reason. Permission bits alone
// do not tell (root ignores them, a read-only mount does not show in them), so it tries.
std::string probe_writable(const fs::path& dir) {
  std::string name = (dir / ".dlc_write_probe_XXXXXX").string();
  std::vector<char> buf(name.begin(), name.end());
  buf.push_back('\0');
  const int fd = ::mkstemp(buf.data());
  if (fd < 0) return std::strerror(errno);
  ::close(fd);
  ::unlink(buf.data());
  return "";
}

}  // namespace

std::string check_output_file(const std::string& option, const std::string& path, bool overwrite,
                              const std::string& force_flag) {
  if (path.empty()) return option + ": empty path";
  const std::string what = option + " " + path;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::exists(st)) {
    if (fs::is_directory(st)) return what + " is a directory; give a file name";
    if (!overwrite)
      return what + " already exists; remove it or pass " + force_flag + " to replace it";
  }
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  const fs::file_status dir_st = fs::status(dir, ec);
  if (!fs::exists(dir_st)) return what + ": directory " + dir.string() + " does not exist";
  if (!fs::is_directory(dir_st)) return what + ": " + dir.string() + " is not a directory";
  if (const std::string err = probe_writable(dir); !err.empty())
    return what + ": cannot write in " + dir.string() + ": " + err;
  return "";
}

std::string prepare_output_dir(const std::string& option, const std::string& path) {
  if (path.empty()) return option + ": empty path";
  const std::string what = option + " " + path;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    return what + " exists and is not a directory; give a directory";
  if (!fs::exists(st)) {
    fs::create_directories(path, ec);
    if (ec) return what + ": cannot create the directory: " + ec.message();
  }
  if (const std::string err = probe_writable(path); !err.empty())
    return what + ": cannot write in the directory: " + err;
  return "";
}

void write_text_atomically(const std::string& path, const std::string& text) {
  // A fixed name beside the target: the next write replaces a temp file a kill left behind.
  const std::string tmp = path + ".tmp";
  const auto fail = [&](const std::string& step, int error) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + path + " (" + step + "): " + std::strerror(error));
  };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      fail("write", e);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    fail("fsync", e);
  }
  if (::close(fd) != 0) fail("close", errno);
  if (::rename(tmp.c_str(), path.c_str()) != 0) fail("rename", errno);
}

}  // namespace dlc::cli
