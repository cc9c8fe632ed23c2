#include "dlc_protocol/key_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace dlc::protocol {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw KeyFileError("key file " + path + ": " + what);
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

}  // namespace

std::string default_key_path() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  if (xdg && *xdg) return std::string(xdg) + "/dlc/psk.key";
  const char* home = std::getenv("HOME");
  if (home && *home) return std::string(home) + "/.config/dlc/psk.key";
  throw KeyFileError("no key file given and neither XDG_CONFIG_HOME nor HOME is set");
}

std::string key_to_hex(const Key& key) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::uint8_t b : key) {
    s += digits[b >> 4];
    s += digits[b & 15];
  }
  return s;
}

Key read_key_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    fail(path, std::string(std::strerror(errno)) +
                   " (the server creates it on first start; copy it to the client)");
  if (!S_ISREG(st.st_mode)) fail(path, "is not a regular file");
  if (st.st_mode & (S_IRWXG | S_IRWXO)) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    fail(path, std::string("mode ") + mode +
                   " lets group or others access the key; run: chmod 600 " + path);
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) fail(path, "cannot be opened for reading");
  std::ostringstream ss;
  ss << f.rdbuf();
  const std::string content = ss.str();
  if (content.empty()) fail(path, "is empty (expected 64 hex digits or 32 raw bytes)");
  Key key{};
  if (content.size() == kKeySize) {
    // Exactly 32 bytes: raw, unless it happens to be only half a hex key (never valid).
    for (std::size_t i = 0; i < kKeySize; ++i) key[i] = static_cast<std::uint8_t>(content[i]);
    return key;
  }
  const std::string hex = trim(content);
  if (hex.size() != 2 * kKeySize)
    fail(path, "has " + std::to_string(content.size()) +
                   " bytes; expected 64 hex digits (optionally with a trailing newline) or 32 raw "
                   "bytes");
  for (std::size_t i = 0; i < kKeySize; ++i) {
    const int hi = hex_value(hex[2 * i]), lo = hex_value(hex[2 * i + 1]);
    if (hi < 0 || lo < 0)
      fail(path, "is neither 32 raw bytes nor 64 hex digits (bad character at offset " +
                     std::to_string(2 * i) + ")");
    key[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return key;
}

Key create_key_file(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  std::error_code ec;
  if (fs::exists(p, ec)) fail(path, "already exists; refusing to replace a key");
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::exists(dir, ec)) {
    fs::create_directories(dir, ec);
    if (ec) fail(path, "cannot create directory " + dir.string() + ": " + ec.message());
    fs::permissions(dir, fs::perms::owner_all, fs::perm_options::replace, ec);
  }
  const Key key = random_key();
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) fail(path, std::string("cannot create ") + tmp + ": " + std::strerror(errno));
  const std::string text = key_to_hex(key) + "\n";
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()) &&
                  ::fchmod(fd, 0600) == 0 && ::fsync(fd) == 0;
  const int saved = errno;
  ::close(fd);
  if (!ok) {
    ::unlink(tmp.c_str());
    fail(path, std::string("cannot write ") + tmp + ": " + std::strerror(saved));
  }
  // link() + unlink() instead of rename(): it fails instead of replacing a key created meanwhile.
  if (::link(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    fail(path, std::string("cannot move the new key into place: ") + std::strerror(e));
  }
  ::unlink(tmp.c_str());
  return key;
}

Key load_or_create_key_file(const std::string& path, bool* created) {
  struct stat st {};
  const bool exists = ::lstat(path.c_str(), &st) == 0;
  if (created) *created = !exists;
  return exists ? read_key_file(path) : create_key_file(path);
}

}  // namespace dlc::protocol
