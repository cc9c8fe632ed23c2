#include "dlc_protocol/robot_key.hpp"

#include <sodium.h>

#include <stdexcept>

namespace dlc::protocol {
namespace {

constexpr char kKdfContext[crypto_kdf_CONTEXTBYTES + 1] = "dlc.v2k1";
constexpr std::uint64_t kToServerSubkey = 1, kToRobotSubkey = 2, kKeyIdSubkey = 3;

Key derive(const Key& master, std::uint64_t subkey) {
  static_assert(crypto_kdf_KEYBYTES == kKeySize, "kdf key size");
  ensure_sodium();
  Key out{};
  crypto_kdf_derive_from_key(out.data(), out.size(), subkey, kKdfContext, master.data());
  return out;
}

}  // namespace

std::uint32_t key_id(const Key& key) {
  Key material = derive(key, kKeyIdSubkey);
  const std::uint32_t id = (std::uint32_t{material[0]} << 24) | (std::uint32_t{material[1]} << 16) |
                           (std::uint32_t{material[2]} << 8) | material[3];
  sodium_memzero(material.data(), material.size());
  return id == 0 ? 1 : id;
}

RobotKey::RobotKey(const Key& key, std::string name)
    : name_(std::move(name)),
      id_(key_id(key)),
      master_(key),
      to_server_(derive(key, kToServerSubkey)),
      to_robot_(derive(key, kToRobotSubkey)) {}

RobotKey::~RobotKey() {
  sodium_memzero(master_.data(), master_.size());
  sodium_memzero(to_server_.data(), to_server_.size());
  sodium_memzero(to_robot_.data(), to_robot_.size());
}

void KeyRing::add(const RobotKey& key) {
  for (const RobotKey& k : keys_) {
    if (k.name() == key.name())
      throw std::invalid_argument("two keys are named '" + key.name() + "'");
    if (k.id() == key.id())
      throw std::invalid_argument("keys '" + k.name() + "' and '" + key.name() +
                                  "' have the same key id (the same key?); give each robot its "
                                  "own key");
  }
  keys_.push_back(key);
}

int KeyRing::find(std::uint32_t id) const {
  for (std::size_t i = 0; i < keys_.size(); ++i)
    if (keys_[i].id() == id) return static_cast<int>(i);
  return -1;
}

}  // namespace dlc::protocol
