#include "dlc_protocol/auth.hpp"

#include <sodium.h>

#include <cstring>
#include <stdexcept>

namespace dlc::protocol {

static_assert(kKeySize == crypto_auth_KEYBYTES, "key size");
static_assert(32 == crypto_auth_BYTES, "tag size");

void ensure_sodium() {
  static const int rc = sodium_init();  // thread-safe static init; sodium_init is idempotent
  if (rc < 0) throw std::runtime_error("libsodium could not be initialised");
}

void compute_tag(const Key& key, const std::uint8_t* data, std::size_t size, std::uint8_t* tag) {
  ensure_sodium();
  crypto_auth(tag, data, size, key.data());
}

bool verify_tag(const Key& key, const std::uint8_t* data, std::size_t size,
                const std::uint8_t* tag) {
  ensure_sodium();
  return crypto_auth_verify(tag, data, size, key.data()) == 0;
}

static_assert(sizeof(crypto_auth_hmacsha512256_state) == 416, "TagKey::kStateBytes");

TagKey::TagKey(const Key& key) {
  ensure_sodium();
  auto* state = reinterpret_cast<crypto_auth_hmacsha512256_state*>(keyed_);
  crypto_auth_hmacsha512256_init(state, key.data(), key.size());
}

TagKey::~TagKey() {
  sodium_memzero(keyed_, sizeof keyed_);
}

void TagKey::tag(const std::uint8_t* data, std::size_t size, std::uint8_t* out) const {
  crypto_auth_hmacsha512256_state state;
  std::memcpy(&state, keyed_, sizeof state);
  crypto_auth_hmacsha512256_update(&state, data, size);
  crypto_auth_hmacsha512256_final(&state, out);
  sodium_memzero(&state, sizeof state);
}

bool TagKey::verify(const std::uint8_t* data, std::size_t size, const std::uint8_t* tag) const {
  std::uint8_t expected[crypto_auth_hmacsha512256_BYTES];
  this->tag(data, size, expected);
  const bool ok = crypto_verify_32(tag, expected) == 0;
  sodium_memzero(expected, sizeof expected);
  return ok;
}

Key random_key() {
  ensure_sodium();
  Key k;
  crypto_auth_keygen(k.data());
  return k;
}

}  // namespace dlc::protocol
