// proto/README.md's worked byte example is what dlc_wire_example prints, and those bytes open with
// the protocol's own Opener into the request they claim to be.
#include <catch2/catch.hpp>
#include <string>

#include "dlc.pb.h"
#include "dlc_protocol/framing.hpp"
#include "test_support.hpp"

namespace {

std::string readme_block() {
  const std::string text = dlc_test::read_text(std::string(DLC_SOURCE_DIR) + "/proto/README.md");
  const std::string begin = "<!-- wire-example:begin -->\n", end = "<!-- wire-example:end -->";
  const auto a = text.find(begin), b = text.find(end);
  REQUIRE(a != std::string::npos);
  REQUIRE(b != std::string::npos);
  return text.substr(a + begin.size(), b - a - begin.size());
}

}  // namespace

TEST_CASE("proto/README.md's byte example is dlc_wire_example's output", "[protocol][docs][cli]") {
  dlc_test::TempDir dir("wire_example");
  const auto run = dlc_test::run_tool(dir, "dlc_wire_example", "");
  REQUIRE(run.exit_code == 0);
  CHECK(run.out == readme_block());
  // The dump's bytes are a datagram the server side opens (the timestamp aside: a fixed 2026-01-01
  // stamp, so the opener here does not judge time).
  std::vector<std::uint8_t> bytes;
  std::size_t pos = run.out.find("datagram (");
  REQUIRE(pos != std::string::npos);
  pos = run.out.find('\n', pos) + 1;
  while (pos < run.out.size() && run.out.compare(pos, 3, "```") != 0) {
    const std::size_t eol = run.out.find('\n', pos);
    for (std::size_t k = pos + 6; k + 1 < eol; k += 3)
      bytes.push_back(static_cast<std::uint8_t>(std::stoi(run.out.substr(k, 2), nullptr, 16)));
    pos = eol + 1;
  }
  REQUIRE(bytes.size() == 110);
  dlc::protocol::Key key;
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = static_cast<std::uint8_t>(i + 1);
  dlc::protocol::OpenerOptions o;
  o.freshness.check_time = false;
  dlc::protocol::Opener opener(key, o);
  dlc::protocol::DropCounters drops;
  const auto d = opener.open(bytes.data(), bytes.size(), drops);
  REQUIRE(d);
  dlc::v1::PlanRequest r;
  REQUIRE(r.ParseFromString(d->payload));
  CHECK(r.motion() == "vertical_jump");
  CHECK(r.request_id() == d->header.request_id);
  CHECK(d->header.timestamp_us == 1767225600000000ull);
}
