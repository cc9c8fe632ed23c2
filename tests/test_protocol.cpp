// dlc_protocol: framing round trip, authentication, anti-replay, chunking and reassembly, memory
// bounds and eviction, key files, and real UDP datagrams on loopback.
#include <sys/stat.h>

#include <algorithm>
#include <boost/asio.hpp>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "dlc_protocol/chunker.hpp"
#include "dlc_protocol/framing.hpp"
#include "dlc_protocol/key_file.hpp"
#include "dlc_protocol/reassembler.hpp"

using namespace dlc::protocol;
using Clock = std::chrono::steady_clock;

namespace {

Key test_key(std::uint8_t seed) {
  Key k;
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(seed + 7 * i);
  return k;
}

std::string random_message(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>(rng() & 0xFF);
  return s;
}

std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("dlc_protocol_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace

TEST_CASE("header encodes big-endian and round-trips", "[protocol]") {
  Header h;
  h.type = MessageType::plan_response;
  h.key_id = 0x01020304;
  h.session = 0x0A0B0C0D0E0F1011ull;
  h.sequence = 0x1112131415161718ull;
  h.timestamp_us = 0x6162636465666768ull;
  h.request_id = 0x2122232425262728ull;
  h.chunk_index = 0x3132;
  h.chunk_count = 0x4142;
  h.payload_length = 0x5152;
  std::uint8_t buf[kHeaderSize];
  encode_header(h, buf);
  CHECK(buf[0] == 'D');
  CHECK(buf[1] == 'L');
  CHECK(buf[2] == 'C');
  CHECK(buf[3] == 'P');
  CHECK(buf[4] == 2);
  CHECK(buf[5] == 2);
  CHECK(buf[8] == 0x01);
  CHECK(buf[11] == 0x04);
  CHECK(buf[12] == 0x0A);
  CHECK(buf[19] == 0x11);
  CHECK(buf[20] == 0x11);
  CHECK(buf[27] == 0x18);
  CHECK(buf[28] == 0x61);
  CHECK(buf[35] == 0x68);
  CHECK(buf[36] == 0x21);
  CHECK(buf[44] == 0x31);
  CHECK(buf[46] == 0x41);
  CHECK(buf[48] == 0x51);
  CHECK(buf[50] == 0);
  const Header d = decode_header(buf);
  CHECK(d.magic == kMagic);
  CHECK(d.type == h.type);
  CHECK(d.key_id == h.key_id);
  CHECK(d.session == h.session);
  CHECK(d.timestamp_us == h.timestamp_us);
  CHECK(d.sequence == h.sequence);
  CHECK(d.request_id == h.request_id);
  CHECK(d.chunk_index == h.chunk_index);
  CHECK(d.chunk_count == h.chunk_count);
  CHECK(d.payload_length == h.payload_length);
}

TEST_CASE("a sealed datagram opens and every flipped bit is rejected", "[protocol]") {
  const Key key = test_key(1);
  Sealer sealer(key, 42);
  const Bytes dg = sealer.seal(MessageType::plan_request, 99, 0, 1, std::string("hello"));
  REQUIRE(dg.size() == kOverhead + 5);
  {
    Opener opener(key);
    DropCounters drops;
    const auto d = opener.open(dg.data(), dg.size(), drops);
    REQUIRE(d);
    CHECK(d->payload == "hello");
    CHECK(d->header.session == 42);
    CHECK(d->header.key_id == key_id(key));
    CHECK(d->header.request_id == 99);
    CHECK(drops.total() == 0);
  }
  // Any single flipped bit: the datagram is dropped (by its check, never accepted).
  for (std::size_t byte = 0; byte < dg.size(); ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      Bytes bad = dg;
      bad[byte] ^= static_cast<std::uint8_t>(1u << bit);
      Opener opener(key);
      DropCounters drops;
      REQUIRE_FALSE(opener.open(bad.data(), bad.size(), drops));
      REQUIRE(drops.total() == 1);
    }
  }
  // The payload travels encrypted: "hello" is not in the datagram.
  CHECK(std::search(dg.begin(), dg.end(), std::begin("hello"), std::end("hello") - 1) == dg.end());
  // Another robot's key: its key id is not this one (unknown key); the same key id with another
  // key (a forged header): bad tag.
  Opener other(test_key(2));
  DropCounters drops;
  CHECK_FALSE(other.open(dg.data(), dg.size(), drops));
  CHECK(drops.get(DropReason::unknown_key) == 1);
  Bytes forged = Sealer(test_key(2), 42).seal(MessageType::plan_request, 99, 0, 1, "hello");
  Header fh = decode_header(forged.data());
  fh.key_id = key_id(key);
  encode_header(fh, forged.data());
  Opener mine(key);
  CHECK_FALSE(mine.open(forged.data(), forged.size(), drops));
  CHECK(drops.get(DropReason::bad_tag) == 1);
}

TEST_CASE("malformed datagrams are counted by reason", "[protocol]") {
  const Key key = test_key(3);
  Sealer sealer(key, 7);
  Opener opener(key);
  DropCounters drops;
  Bytes dg = sealer.seal(MessageType::status_request, 1, 0, 1, std::string("x"));
  Bytes truncated(dg.begin(), dg.end() - 1);
  CHECK_FALSE(opener.open(truncated.data(), truncated.size(), drops));
  CHECK(drops.get(DropReason::truncated) == 1);
  Bytes longer = dg;
  longer.push_back(0);
  CHECK_FALSE(opener.open(longer.data(), longer.size(), drops));
  CHECK(drops.get(DropReason::oversize) == 1);
  Bytes huge(kDefaultMaxDatagram + 1, 0);
  CHECK_FALSE(opener.open(huge.data(), huge.size(), drops));
  CHECK(drops.get(DropReason::oversize) == 2);
  Bytes magic = dg;
  magic[0] = 'X';
  CHECK_FALSE(opener.open(magic.data(), magic.size(), drops));
  CHECK(drops.get(DropReason::bad_magic) == 1);
  Bytes version = dg;
  version[4] = 1;
  CHECK_FALSE(opener.open(version.data(), version.size(), drops));
  CHECK(drops.get(DropReason::bad_version) == 1);
  Bytes type = dg;
  type[5] = 9;
  CHECK_FALSE(opener.open(type.data(), type.size(), drops));
  CHECK(drops.get(DropReason::bad_type) == 1);
  const Bytes bad_index = sealer.seal(MessageType::plan_request, 1, 3, 2, std::string("x"));
  CHECK_FALSE(opener.open(bad_index.data(), bad_index.size(), drops));
  CHECK(drops.get(DropReason::bad_chunk_index) == 1);
  CHECK(opener.open(dg.data(), dg.size(), drops));
}

TEST_CASE("replay window: once per sequence, reordering inside the window, too old refused",
          "[protocol]") {
  ReplayWindow w(128);
  CHECK_FALSE(w.accept(0));
  CHECK(w.accept(5));
  CHECK_FALSE(w.accept(5));
  CHECK(w.accept(3));  // late but inside the window
  CHECK_FALSE(w.accept(3));
  CHECK(w.accept(200));
  CHECK_FALSE(w.accept(72));  // 200 - 72 = 128: outside
  CHECK(w.accept(73));
  CHECK_FALSE(w.accept(73));
  CHECK(w.accept(100000));
  CHECK_FALSE(w.accept(200));

  const Key key = test_key(4);
  Sealer sealer(key, 11);
  Opener opener(key);
  DropCounters drops;
  const Bytes a = sealer.seal(MessageType::plan_request, 1, 0, 1, std::string("a"));
  const Bytes b = sealer.seal(MessageType::plan_request, 1, 0, 1, std::string("b"));
  CHECK(opener.open(b.data(), b.size(), drops));
  CHECK(opener.open(a.data(), a.size(), drops));
  CHECK_FALSE(opener.open(a.data(), a.size(), drops));
  CHECK_FALSE(opener.open(b.data(), b.size(), drops));
  CHECK(drops.get(DropReason::replay) == 2);
  // Another sender has its own window.
  Sealer other(key, 12);
  const Bytes c = other.seal(MessageType::plan_request, 1, 0, 1, std::string("c"));
  CHECK(opener.open(c.data(), c.size(), drops));
}

TEST_CASE("chunker: sizes, limits and reassembly in any order", "[protocol]") {
  const Key key = test_key(5);
  Sealer sealer(key, 21);
  const std::string msg = random_message(50000, 1);
  const auto dgs = chunk_message(sealer, MessageType::plan_response, 77, msg);
  CHECK(dgs.size() == (msg.size() + 1331) / 1332);
  for (const auto& d : dgs) CHECK(d.size() <= kDefaultMaxDatagram);
  CHECK(split_message("", 1400).size() == 1);
  CHECK(split_message(std::string(1332, 'a'), 1400).size() == 1);
  CHECK(split_message(std::string(1333, 'a'), 1400).size() == 2);
  CHECK(split_message(std::string(1100, 'a'), 600).size() == 3);
  CHECK_THROWS(split_message("abc", 50));

  std::vector<std::size_t> order(dgs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::mt19937 rng(3);
  std::shuffle(order.begin(), order.end(), rng);
  Opener opener(key);
  Reassembler r;
  DropCounters drops;
  std::optional<Message> done;
  const auto now = Clock::now();
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto& dg = dgs[order[k]];
    const auto d = opener.open(dg.data(), dg.size(), drops);
    REQUIRE(d);
    if (k == order.size() / 2) {
      // A duplicate chunk (re-sent with a new sequence) is counted, not stored twice.
      const Bytes again = sealer.seal(MessageType::plan_response, 77, d->header.chunk_index,
                                      d->header.chunk_count, d->payload);
      r.add(*d, now, drops);
      const auto d2 = opener.open(again.data(), again.size(), drops);
      REQUIRE(d2);
      CHECK_FALSE(r.add(*d2, now, drops));
      CHECK(drops.get(DropReason::duplicate_chunk) == 1);
      CHECK(r.missing(0, 21, MessageType::plan_response, 77).size() == order.size() - k - 1);
      continue;
    }
    auto m = r.add(*d, now, drops);
    if (k + 1 < order.size()) {
      CHECK_FALSE(m);
    } else {
      done = std::move(m);
    }
  }
  REQUIRE(done);
  CHECK(done->bytes == msg);
  CHECK(done->request_id == 77);
  CHECK(r.partial_messages() == 0);
  CHECK(r.partial_bytes() == 0);
  // A late copy of a chunk of a completed message opens a partial message, evicted later; a
  // retry of the whole message is reassembled again.
  const Bytes late = sealer.seal(MessageType::plan_response, 77, 0,
                                 static_cast<std::uint16_t>(dgs.size()), std::string("zz"));
  const auto dl = opener.open(late.data(), late.size(), drops);
  REQUIRE(dl);
  CHECK_FALSE(r.add(*dl, now, drops));
  CHECK(r.partial_messages() == 1);
  r.expire(now + std::chrono::seconds(3), drops);
  CHECK(drops.get(DropReason::evicted) == 1);
  CHECK(r.partial_messages() == 0);
  std::optional<Message> again;
  for (const auto& dg : chunk_message(sealer, MessageType::plan_response, 77, msg))
    if (auto d = opener.open(dg.data(), dg.size(), drops)) again = r.add(*d, now, drops);
  REQUIRE(again);
  CHECK(again->bytes == msg);
}

TEST_CASE("reassembler: inconsistent chunk count, eviction and memory bounds", "[protocol]") {
  ReassemblerOptions opt;
  opt.max_partial_messages = 2;
  opt.max_partial_bytes = 3000;
  opt.timeout = std::chrono::milliseconds(100);
  Reassembler r(opt);
  DropCounters drops;
  auto chunk = [](std::uint64_t req, std::uint16_t idx, std::uint16_t count, std::size_t n) {
    Datagram d;
    d.header.type = MessageType::plan_response;
    d.header.session = 1;
    d.header.request_id = req;
    d.header.chunk_index = idx;
    d.header.chunk_count = count;
    d.payload.assign(n, 'x');
    d.header.payload_length = static_cast<std::uint16_t>(n);
    return d;
  };
  const auto t0 = Clock::now();
  CHECK_FALSE(r.add(chunk(1, 0, 3, 1000), t0, drops));
  CHECK_FALSE(r.add(chunk(1, 1, 4, 1000), t0, drops));
  CHECK(drops.get(DropReason::inconsistent_chunk_count) == 1);
  CHECK_FALSE(r.add(chunk(2, 0, 3, 1000), t0, drops));
  CHECK(r.partial_messages() == 2);
  // A third partial message exceeds max_partial_messages.
  CHECK_FALSE(r.add(chunk(3, 0, 3, 100), t0, drops));
  CHECK(drops.get(DropReason::memory_bound) == 1);
  // Byte bound: 2000 held, 1001 more would exceed 3000.
  CHECK_FALSE(r.add(chunk(1, 1, 3, 1001), t0, drops));
  CHECK(drops.get(DropReason::memory_bound) == 2);
  CHECK(r.partial_bytes() == 2000);
  // Message 1 stays active, message 2 goes stale and is evicted.
  const auto t1 = t0 + std::chrono::milliseconds(80);
  CHECK_FALSE(r.add(chunk(1, 1, 3, 500), t1, drops));
  r.expire(t0 + std::chrono::milliseconds(150), drops);
  CHECK(drops.get(DropReason::evicted) == 1);
  CHECK(r.partial_messages() == 1);
  CHECK(r.missing(0, 1, MessageType::plan_response, 1) == std::vector<std::uint16_t>{2});
  // Eviction happens also when a new message needs room.
  CHECK_FALSE(r.add(chunk(4, 0, 2, 10), t0 + std::chrono::milliseconds(150), drops));
  CHECK_FALSE(r.add(chunk(5, 0, 2, 10), t0 + std::chrono::milliseconds(300), drops));
  CHECK(drops.get(DropReason::evicted) == 3);
  const auto m = r.add(chunk(5, 1, 2, 10), t0 + std::chrono::milliseconds(300), drops);
  REQUIRE(m);
  CHECK(m->bytes.size() == 20);
  // A chunk_count that would exceed the message bound is refused up front.
  CHECK_FALSE(r.add(chunk(9, 0, 60000, 10), t0, drops));
  CHECK(drops.get(DropReason::request_too_large) == 1);
}

TEST_CASE("key files: hex and raw, permissions, length, creation", "[protocol]") {
  const std::string dir = temp_dir("keys");
  const Key key = test_key(9);
  auto write = [](const std::string& path, const std::string& content, mode_t mode) {
    {
      std::ofstream f(path, std::ios::binary);
      f << content;
    }
    ::chmod(path.c_str(), mode);
  };
  write(dir + "/hex.key", key_to_hex(key) + "\n", 0600);
  CHECK(read_key_file(dir + "/hex.key") == key);
  write(dir + "/raw.key", std::string(key.begin(), key.end()), 0400);
  CHECK(read_key_file(dir + "/raw.key") == key);
  write(dir + "/open.key", key_to_hex(key), 0644);
  CHECK_THROWS_WITH(read_key_file(dir + "/open.key"), Catch::Contains("chmod 600"));
  write(dir + "/group.key", key_to_hex(key), 0640);
  CHECK_THROWS_AS(read_key_file(dir + "/group.key"), KeyFileError);
  write(dir + "/empty.key", "", 0600);
  CHECK_THROWS_WITH(read_key_file(dir + "/empty.key"), Catch::Contains("empty"));
  write(dir + "/short.key", key_to_hex(key).substr(0, 60), 0600);
  CHECK_THROWS_WITH(read_key_file(dir + "/short.key"), Catch::Contains("expected 64 hex"));
  write(dir + "/bad.key", std::string(64, 'g'), 0600);
  CHECK_THROWS_WITH(read_key_file(dir + "/bad.key"), Catch::Contains("bad character"));
  CHECK_THROWS_WITH(read_key_file(dir + "/missing.key"), Catch::Contains("No such file"));

  const std::string created = dir + "/sub/dir/psk.key";
  bool was_created = false;
  const Key k1 = load_or_create_key_file(created, &was_created);
  CHECK(was_created);
  struct stat st {};
  REQUIRE(::stat(created.c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == 0600);
  const Key k2 = load_or_create_key_file(created, &was_created);
  CHECK_FALSE(was_created);
  CHECK(k1 == k2);
  CHECK_THROWS_WITH(create_key_file(created), Catch::Contains("already exists"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("real UDP datagrams on loopback: chunked message reassembled", "[protocol][udp]") {
  namespace asio = boost::asio;
  using asio::ip::udp;
  const Key key = test_key(6);
  asio::io_context io;
  udp::socket rx(io, udp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  rx.set_option(asio::socket_base::receive_buffer_size(1 << 20));
  const udp::endpoint target = rx.local_endpoint();

  const std::string msg = random_message(20000, 7);
  std::thread sender([&] {
    asio::io_context io2;
    udp::socket tx(io2, udp::endpoint(udp::v4(), 0));
    Sealer sealer(key, 5);
    auto dgs = chunk_message(sealer, MessageType::plan_response, 1234, msg);
    std::reverse(dgs.begin(), dgs.end());  // arrives in reverse order
    // A forged datagram (wrong key) is dropped on the way.
    Sealer forger(test_key(7), 5);
    const Bytes forged = forger.seal(MessageType::plan_response, 1234, 0, 1, std::string("evil"));
    tx.send_to(asio::buffer(forged), target);
    for (const auto& d : dgs) tx.send_to(asio::buffer(d), target);
  });

  Opener opener(key);
  Reassembler r;
  DropCounters drops;
  std::optional<Message> done;
  std::array<std::uint8_t, 2048> buf;
  rx.non_blocking(true);
  const auto give_up = Clock::now() + std::chrono::seconds(5);
  while (!done && Clock::now() < give_up) {
    udp::endpoint from;
    boost::system::error_code ec;
    const std::size_t n = rx.receive_from(asio::buffer(buf), from, 0, ec);
    if (ec == asio::error::would_block) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    REQUIRE_FALSE(ec);
    if (auto d = opener.open(buf.data(), n, drops)) done = r.add(*d, Clock::now(), drops);
  }
  sender.join();
  REQUIRE(done);
  CHECK(done->bytes == msg);
  CHECK(drops.get(DropReason::unknown_key) == 1);  // the forger's key id is not ours
}
