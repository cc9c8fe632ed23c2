#include "dlc_cli/output_paths.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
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

}  // namespace dlc::cli
