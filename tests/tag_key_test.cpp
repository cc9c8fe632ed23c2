// TagKey (the HMAC key's padded blocks hashed once) gives exactly the tags of compute_tag, and
// verifies like verify_tag: for lengths around SHA-512's 128-byte block and a whole datagram.
#include <catch2/catch.hpp>
#include <vector>

#include "dlc_protocol/auth.hpp"
#include "dlc_protocol/framing.hpp"

TEST_CASE("TagKey tags equal compute_tag's and verify like verify_tag", "[protocol]") {
  const dlc::protocol::Key key = dlc::protocol::random_key();
  const dlc::protocol::TagKey tag_key(key);
  for (const std::size_t n : {0, 1, 36, 111, 112, 127, 128, 129, 255, 256, 1368, 1400, 65535}) {
    INFO(n << " bytes");
    std::vector<std::uint8_t> data(n);
    for (std::size_t i = 0; i < n; ++i) data[i] = static_cast<std::uint8_t>(i * 7 + n);
    std::uint8_t a[32], b[32];
    dlc::protocol::compute_tag(key, data.data(), n, a);
    tag_key.tag(data.data(), n, b);
    CHECK(std::vector<std::uint8_t>(a, a + 32) == std::vector<std::uint8_t>(b, b + 32));
    CHECK(tag_key.verify(data.data(), n, a));
    a[n % 32] ^= 0x10;
    CHECK_FALSE(tag_key.verify(data.data(), n, a));
    if (n > 0) {
      data[n / 2] ^= 1;
      CHECK_FALSE(tag_key.verify(data.data(), n, b));
      CHECK(dlc::protocol::verify_tag(key, data.data(), n, b) == tag_key.verify(data.data(), n, b));
    }
  }
  // Another key gives other tags.
  const dlc::protocol::TagKey other(dlc::protocol::random_key());
  const std::uint8_t msg[3] = {1, 2, 3};
  std::uint8_t t[32];
  tag_key.tag(msg, 3, t);
  CHECK_FALSE(other.verify(msg, 3, t));
}

TEST_CASE("A datagram sealed with the keyed state opens with the plain HMAC and back",
          "[protocol]") {
  const dlc::protocol::Key key = dlc::protocol::random_key();
  dlc::protocol::Sealer sealer(key, 9);
  const std::string payload(1332, 'p');
  const auto dg = sealer.seal(dlc::protocol::MessageType::plan_response, 5, 0, 1, payload);
  const std::size_t body = dg.size() - dlc::protocol::kTagSize;
  CHECK(dlc::protocol::verify_tag(key, dg.data(), body, dg.data() + body));
  dlc::protocol::Opener opener(key);
  dlc::protocol::DropCounters drops;
  const auto opened = opener.open(dg.data(), dg.size(), drops);
  REQUIRE(opened);
  CHECK(opened->payload == payload);
}
