#pragma once
// Keys (32 bytes) and libsodium's crypto_auth tags (HMAC-SHA512-256): dlc.v2 seals with an AEAD
// (framing.hpp); the HMAC tags remain for recognising and answering dlc.v1 clients (legacy_v1.hpp).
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

}  // namespace dlc::protocol
