#include "dlc_protocol/key_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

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
  // Open first, then check the file that was opened (fstat), so the checked file is the one read.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0)
    fail(path, std::string(std::strerror(errno)) +
                   " (the server creates it on first start; copy it to the client)");
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) fail(path, std::string("cannot stat: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) fail(path, "is not a regular file");
  if (st.st_mode & (S_IRWXG | S_IRWXO)) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    fail(path, std::string("mode ") + mode +
                   " lets group or others access the key; run: chmod 600 " + path);
  }
  if (st.st_size > 4096) fail(path, "is " + std::to_string(st.st_size) + " bytes, not a key");
  std::string content;
  char buf[4097];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(path, std::string("cannot be read: ") + std::strerror(errno));
    if (n == 0) break;
    content.append(buf, static_cast<std::size_t>(n));
    if (content.size() > 4096) fail(path, "grew while it was read; not a key file");
  }
  if (content.empty()) fail(path, "is empty (expected 64 hex digits or 32 raw bytes)");
  Key key{};
  if (content.size() == kKeySize) {
    // 32 bytes of hex digits and whitespace are half a hex key (a truncated copy), not a raw key:
    // a random raw key looks like that with probability (22/256)^32.
    const bool looks_like_text = std::all_of(content.begin(), content.end(), [](char c) {
      return hex_value(c) >= 0 || std::isspace(static_cast<unsigned char>(c));
    });
    if (looks_like_text)
      fail(path,
           "holds 32 characters of hex text: half of a 64-digit key (truncated copy?); "
           "copy the server's key file again");
    for (std::size_t i = 0; i < kKeySize; ++i) key[i] = static_cast<std::uint8_t>(content[i]);
  } else {
    const std::string hex = trim(content);
    if (hex.size() != 2 * kKeySize)
      fail(path, "has " + std::to_string(content.size()) +
                     " bytes; expected 64 hex digits (optionally with a trailing newline) or 32 "
                     "raw bytes");
    for (std::size_t i = 0; i < kKeySize; ++i) {
      const int hi = hex_value(hex[2 * i]), lo = hex_value(hex[2 * i + 1]);
      if (hi < 0 || lo < 0)
        fail(path, "is neither 32 raw bytes nor 64 hex digits (bad character at offset " +
                       std::to_string(2 * i) + ")");
      key[i] = static_cast<std::uint8_t>(hi * 16 + lo);
    }
  }
  if (std::all_of(key.begin(), key.end(), [](std::uint8_t b) { return b == 0; }))
    fail(path,
         "holds an all-zero key (a placeholder, not a secret); delete it and let the server "
         "create a new one");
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
