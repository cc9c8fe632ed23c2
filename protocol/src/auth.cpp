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

Key random_key() {
  ensure_sodium();
  Key k;
  crypto_auth_keygen(k.data());
  return k;
}

}  // namespace dlc::protocol
