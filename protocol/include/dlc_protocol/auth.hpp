#pragma once
// Authentication tags: libsodium crypto_auth (HMAC-SHA512-256) with a pre-shared 32-byte key.
#include <array>
#include <cstddef>
#include <cstdint>

namespace dlc::protocol {

constexpr std::size_t kKeySize = 32;  // crypto_auth_KEYBYTES
using Key = std::array<std::uint8_t, kKeySize>;

// Initialises libsodium once (thread-safe); throws std::runtime_error if it cannot.
void ensure_sodium();
// tag = HMAC-SHA512-256(key, data[0..size)), 32 bytes written to tag.
void compute_tag(const Key& key, const std::uint8_t* data, std::size_t size, std::uint8_t* tag);
// Constant-time comparison of the tag of data with tag.
bool verify_tag(const Key& key, const std::uint8_t* data, std::size_t size,
                const std::uint8_t* tag);
// A fresh random key.
Key random_key();

// The same tags as compute_tag / verify_tag for one key, with the key's two padded HMAC blocks
// hashed once here instead of for every datagram (two SHA-512 blocks fewer per tag: ~13 % of a
// 1400-byte datagram's).
class TagKey {
 public:
  explicit TagKey(const Key& key);
  ~TagKey();  // wipes the keyed state
  TagKey(const TagKey&) = default;
  TagKey& operator=(const TagKey&) = default;
  void tag(const std::uint8_t* data, std::size_t size, std::uint8_t* out) const;
  // Constant-time comparison, as verify_tag.
  bool verify(const std::uint8_t* data, std::size_t size, const std::uint8_t* tag) const;

 private:
  static constexpr std::size_t kStateBytes = 416;  // crypto_auth_hmacsha512256_state
  alignas(16) unsigned char keyed_[kStateBytes];
};

}  // namespace dlc::protocol
