// dlc_wire_example: prints the worked byte example of proto/README.md ("A whole request, byte by
// byte"): one dlc.v2 PlanRequest datagram sealed with a fixed key, session, sequence and
// timestamp, every step a client author has to reproduce, in hex. A test compares the README's
// block with this program's output, so the example cannot drift from the code.
//   dlc_wire_example          prints the Markdown block
#include <cstdio>
#include <string>

#include "dlc.pb.h"
#include "dlc_cli/options.hpp"
#include "dlc_protocol/framing.hpp"
#include "dlc_protocol/robot_key.hpp"

namespace {

std::string hex(const std::uint8_t* p, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    if (i) s += ' ';
    s += digits[p[i] >> 4];
    s += digits[p[i] & 15];
  }
  return s;
}

std::string hex(const std::string& b) {
  return hex(reinterpret_cast<const std::uint8_t*>(b.data()), b.size());
}

// 16 bytes a line, with the offset.
void dump(const std::uint8_t* p, std::size_t n) {
  for (std::size_t i = 0; i < n; i += 16) {
    std::printf("%04zx  %s\n", i, hex(p + i, std::min<std::size_t>(16, n - i)).c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Print the worked byte example of one dlc.v2 PlanRequest datagram (proto/README.md): fixed "
      "key, session, sequence and timestamp, so the bytes are always the same"};
  dlc::cli::setup(app, "dlc_wire_example");
  if (const auto rc = dlc::cli::parse(app, argc, argv)) return *rc;
  dlc::protocol::Key key;
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = static_cast<std::uint8_t>(i + 1);
  const dlc::protocol::RobotKey robot(key, "example");

  dlc::v1::PlanRequest request;
  request.set_request_id(0x0123456789abcdefull);
  request.set_motion("vertical_jump");
  request.mutable_target()->set_apex(0.6);
  request.set_seed(1);
  request.set_use_library(true);
  request.set_trajectory_encoding(dlc::v1::TRAJECTORY_ENCODING_COMPACT_V1);
  const std::string payload = request.SerializeAsString();

  dlc::protocol::Header h;
  h.type = dlc::protocol::MessageType::plan_request;
  h.key_id = robot.id();
  h.session = 0x1122334455667788ull;
  h.sequence = 1;
  h.timestamp_us = 1767225600000000ull;  // 2026-01-01 00:00:00 UTC
  h.request_id = request.request_id();
  h.chunk_index = 0;
  h.chunk_count = 1;
  std::vector<std::uint8_t> d(dlc::protocol::kOverhead + payload.size());
  dlc::protocol::seal_datagram(robot, h, reinterpret_cast<const std::uint8_t*>(payload.data()),
                               payload.size(), d.data());
  const std::size_t n = payload.size();

  std::printf("```\n");
  std::printf("robot key (the key file holds these 32 bytes as 64 hex digits)\n  %s\n",
              hex(key.data(), 32).c_str());
  std::printf("key id = first 4 bytes of crypto_kdf_derive_from_key(32, 3, \"dlc.v2k1\", key)\n");
  std::printf("  %08x\n", robot.id());
  std::printf("robot->server key = crypto_kdf_derive_from_key(32, 1, \"dlc.v2k1\", key)\n  %s\n",
              hex(robot.to_server().data(), 32).c_str());
  std::printf("server->robot key = crypto_kdf_derive_from_key(32, 2, \"dlc.v2k1\", key)\n  %s\n",
              hex(robot.to_robot().data(), 32).c_str());
  std::printf("PlanRequest %s (%zu bytes of protobuf)\n  %s\n", request.ShortDebugString().c_str(),
              n, hex(payload).c_str());
  std::printf("header (52 bytes)\n");
  std::printf("  magic          %s\n", hex(d.data(), 4).c_str());
  std::printf("  version        %s\n", hex(d.data() + 4, 1).c_str());
  std::printf("  type           %s (PlanRequest)\n", hex(d.data() + 5, 1).c_str());
  std::printf("  flags          %s\n", hex(d.data() + 6, 2).c_str());
  std::printf("  key_id         %s\n", hex(d.data() + 8, 4).c_str());
  std::printf("  session        %s\n", hex(d.data() + 12, 8).c_str());
  std::printf("  sequence       %s\n", hex(d.data() + 20, 8).c_str());
  std::printf("  timestamp_us   %s (%llu = 2026-01-01 00:00:00 UTC)\n",
              hex(d.data() + 28, 8).c_str(), static_cast<unsigned long long>(h.timestamp_us));
  std::printf("  request_id     %s\n", hex(d.data() + 36, 8).c_str());
  std::printf("  chunk_index    %s\n", hex(d.data() + 44, 2).c_str());
  std::printf("  chunk_count    %s\n", hex(d.data() + 46, 2).c_str());
  std::printf("  payload_length %s (%zu)\n", hex(d.data() + 48, 2).c_str(), n);
  std::printf("  reserved       %s\n", hex(d.data() + 50, 2).c_str());
  std::printf("nonce = header bytes 12..35 (session, sequence, timestamp_us)\n  %s\n",
              hex(d.data() + 12, 24).c_str());
  std::printf(
      "ciphertext, tag = crypto_aead_xchacha20poly1305_ietf_encrypt_detached(PlanRequest, "
      "ad = header, nonce, robot->server key)\n");
  std::printf("  ciphertext     %s\n", hex(d.data() + 52, n).c_str());
  std::printf("  tag            %s\n", hex(d.data() + 52 + n, 16).c_str());
  std::printf("datagram (%zu bytes = 52 + %zu + 16)\n", d.size(), n);
  dump(d.data(), d.size());
  std::printf("```\n");
  return 0;
}
