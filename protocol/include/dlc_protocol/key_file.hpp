#pragma once
// The pre-shared key file. Format: 64 hexadecimal digits (upper or lower case; surrounding
// whitespace and one trailing newline allowed), or exactly 32 raw bytes. The file must be a regular
// file that group and others cannot access at all (mode 0600 or 0400). Refused as well: an empty
// file, any other length, 32 bytes of hex text (half a hex key, a truncated copy) and an all-zero
// key (a placeholder).
#include <stdexcept>
#include <string>

#include "dlc_protocol/auth.hpp"

namespace dlc::protocol {

struct KeyFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// $XDG_CONFIG_HOME/dlc/psk.key, else $HOME/.config/dlc/psk.key. Throws KeyFileError when neither
// variable is set.
std::string default_key_path();
// Reads and checks a key file; throws KeyFileError with a message naming the file and the fix.
Key read_key_file(const std::string& path);
// Creates a new random key file (hex, mode 0600; parent directories 0700 when missing), written
// to a temporary file in the same directory and renamed over path. Refuses to replace an existing
// file. For the server only: clients never create keys.
Key create_key_file(const std::string& path);
// read_key_file when path exists, otherwise create_key_file. created tells which.
Key load_or_create_key_file(const std::string& path, bool* created = nullptr);
// 64 lower-case hex digits.
std::string key_to_hex(const Key& key);

}  // namespace dlc::protocol
