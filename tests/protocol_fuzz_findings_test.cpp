// Protocol bugs found by the fuzz targets (fuzz/), each kept fixed by a test (and by its input in
// fuzz/regressions/, replayed by ctest):
//  * the reassembler's memory bound covers its bookkeeping, not only the payload: a partial
//    message takes a slot per chunk as soon as its first chunk arrives, so one empty chunk
//    announcing 65535 chunks costs about 2 MiB (fuzz_reassembler: two such partial messages held
//    917 kB under a 4000-byte bound);
//  * the replay window slides to the largest sequence number without looping forever
//    (fuzz_datagram: a timeout; the I/O thread of the server hung on such a datagram).
#include <catch2/catch.hpp>
#include <chrono>
#include <future>
#include <limits>
#include <memory>
#include <thread>

#include "dlc_protocol/chunker.hpp"
#include "dlc_protocol/reassembler.hpp"
#include "dlc_protocol/replay_window.hpp"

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
    d.header.session = 7;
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
    d.header.session = 8;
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

TEST_CASE("replay window: the largest sequence numbers slide the window and end", "[protocol]") {
  // In a detached thread with a time limit: the bug was an endless loop.
  auto result = std::make_shared<std::promise<bool>>();
  auto done = result->get_future();
  std::thread([result] {
    constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();
    ReplayWindow w(1024);
    bool ok = w.accept(kMax - 10) && w.accept(kMax) && !w.accept(kMax) && w.accept(kMax - 5) &&
              !w.accept(kMax - 10) && !w.accept(kMax - 1024) && w.accept(kMax - 1023);
    ReplayGuard guard(64, 2);
    ok = ok && guard.accept(1, kMax - 1) && guard.accept(1, kMax) && !guard.accept(1, kMax - 1);
    result->set_value(ok);
  }).detach();
  REQUIRE(done.wait_for(std::chrono::seconds(10)) == std::future_status::ready);
  CHECK(done.get());
}
