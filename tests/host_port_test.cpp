// The HOST:PORT argument every command-line tool takes for its peer.
#include "dlc_protocol/host_port.hpp"

#include <catch2/catch.hpp>

TEST_CASE("HOST:PORT parses host names, IPv4 and bracketed IPv6, and refuses bad ports",
          "[protocol]") {
  std::string host;
  std::uint16_t port = 0;
  REQUIRE(dlc::protocol::parse_host_port("127.0.0.1:7600", &host, &port));
  CHECK(host == "127.0.0.1");
  CHECK(port == 7600);
  REQUIRE(dlc::protocol::parse_host_port("[::1]:65535", &host, &port));
  CHECK(host == "::1");
  CHECK(port == 65535);
  REQUIRE(dlc::protocol::parse_host_port("robot.local:1", &host, &port));
  CHECK(host == "robot.local");
  for (const char* bad : {"7600", ":7600", "host:", "host:0", "host:65536", "host:76x0", "host:-1",
                          "host: 80", "host:123456"}) {
    INFO(bad);
    CHECK_FALSE(dlc::protocol::parse_host_port(bad, &host, &port));
  }
}
