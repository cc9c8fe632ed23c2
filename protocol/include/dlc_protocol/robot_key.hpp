#pragma once
// One robot's key and what is derived from it (proto/README.md, "Keys"): the key id that names it
// in every datagram header, and one AEAD key per direction, so that a datagram the server sealed
// can never be taken for one a robot sealed (and no nonce is shared between the two). A KeyRing
// holds the keys a server accepts, found by key id.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dlc_protocol/auth.hpp"

namespace dlc::protocol {

class RobotKey {
 public:
  RobotKey(const Key& key, std::string name);
  ~RobotKey();  // wipes the derived keys
  RobotKey(const RobotKey&) = default;
  RobotKey& operator=(const RobotKey&) = default;

  const std::string& name() const { return name_; }
  std::uint32_t id() const { return id_; }
  // The robot's key as read from its file (the dlc.v1 HMAC key, for the migration answer).
  const Key& master() const { return master_; }
  // XChaCha20-Poly1305 key for robot -> server datagrams, and for server -> robot ones.
  const Key& to_server() const { return to_server_; }
  const Key& to_robot() const { return to_robot_; }

 private:
  std::string name_;
  std::uint32_t id_ = 0;
  Key master_{}, to_server_{}, to_robot_{};
};

// The key id of key: the first 4 bytes (big-endian) of crypto_kdf subkey 3 of key, context
// "dlc.v2k1"; never 0 (a derived 0 becomes 1).
std::uint32_t key_id(const Key& key);

class KeyRing {
 public:
  KeyRing() = default;
  explicit KeyRing(const RobotKey& key) { add(key); }
  // Throws std::invalid_argument when the name or the key id is already on the ring.
  void add(const RobotKey& key);
  // Index of the key with this id, or -1.
  int find(std::uint32_t key_id) const;
  const RobotKey& at(std::size_t index) const { return keys_.at(index); }
  std::size_t size() const { return keys_.size(); }
  bool empty() const { return keys_.empty(); }

 private:
  std::vector<RobotKey> keys_;
};

}  // namespace dlc::protocol
