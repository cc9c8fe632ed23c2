// The reassembler's memory bound covers its bookkeeping, not only the payload: a partial message
// takes a slot per chunk as soon as its first chunk arrives, so one empty chunk announcing 65535
// chunks costs about 2 MiB. (Found by fuzz/fuzz_reassembler: 64 such 68-byte datagrams held
// 134 MB while the payload bound of 16 MiB counted 0 bytes.)
#include <catch2/catch.hpp>

#include "dlc_protocol/chunker.hpp"
#include "dlc_protocol/reassembler.hpp"

using namespace dlc::protocol;

TEST_CASE("reassembler: chunk slots count against the byte bound", "[protocol]") {
  ReassemblerOptions opt;  // the server's defaults, with its smallest datagrams (132 bytes)
  opt.max_chunk_payload = max_chunk_payload(132);
  Reassembler r(opt);
  DropCounters drops;
  const auto now = Reassembler::Clock::now();
  const std::size_t slots = Reassembler::slot_bytes(65535);
  CHECK(slots >= 65535 * sizeof(std::string));
  std::size_t accepted = 0;
  for (std::uint64_t id = 1; id <= 64; ++id) {
    Datagram d;
    d.header.type = MessageType::plan_request;
    d.header.sender_id = 7;
    d.header.request_id = id;
    d.header.chunk_index = 0;
    d.header.chunk_count = 65535;
    CHECK_FALSE(r.add(d, now, drops));
    accepted = r.partial_messages();
    CHECK(r.held_bytes() <= opt.max_partial_bytes);
  }
  CHECK(accepted == opt.max_partial_bytes / slots);  // 7 of 64, not all
  CHECK(drops.get(DropReason::memory_bound) == 64 - accepted);
  CHECK(r.partial_bytes() == 0);
  CHECK(r.held_bytes() == accepted * slots);
  // Evicted, they give their slots back, and an ordinary message still reassembles.
  r.expire(now + std::chrono::seconds(3), drops);
  CHECK(r.held_bytes() == 0);
  const std::string message(5000, 'm');
  const auto chunks = split_message(message, 132);
  std::optional<Message> done;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    Datagram d;
    d.header.type = MessageType::plan_response;
    d.header.sender_id = 8;
    d.header.request_id = 1;
    d.header.chunk_index = static_cast<std::uint16_t>(i);
    d.header.chunk_count = static_cast<std::uint16_t>(chunks.size());
    d.payload = chunks[i];
    d.header.payload_length = static_cast<std::uint16_t>(d.payload.size());
    done = r.add(d, now, drops);
    if (i + 1 < chunks.size()) CHECK(r.held_bytes() > r.partial_bytes());
  }
  REQUIRE(done);
  CHECK(done->bytes == message);
  CHECK(r.held_bytes() == 0);
}
