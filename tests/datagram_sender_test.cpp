// The server's batched datagram sender with real datagrams on loopback: a plan-sized burst
// arrives whole and in order, and a subset (a ChunkAck's missing list) is re-sent with fresh
// sequence numbers.
#include "dlc_server/datagram_sender.hpp"

#include <boost/asio.hpp>
#include <catch2/catch.hpp>

#include "dlc_protocol/chunker.hpp"
#include "dlc_protocol/reassembler.hpp"

namespace {

dlc::protocol::Key test_key() {
  dlc::protocol::Key k;
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(11 * i + 2);
  return k;
}

}  // namespace

TEST_CASE("DatagramSender: a plan-sized burst arrives whole on loopback, in batches",
          "[server][udp]") {
  using udp = boost::asio::ip::udp;
  boost::asio::io_context io;
  udp::socket receiver(io, udp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0));
  receiver.set_option(boost::asio::socket_base::receive_buffer_size(4 << 20));
  udp::socket sender_socket(io, udp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0));
  const udp::endpoint to = receiver.local_endpoint();

  // A 200 kB message: 151 chunks of 1332 bytes, more than nine batches.
  std::string message(200000, '\0');
  for (std::size_t i = 0; i < message.size(); ++i) message[i] = static_cast<char>(i * 31 % 251);
  const auto chunks = dlc::protocol::split_message(message);
  REQUIRE(chunks.size() > 9 * dlc::server::kSendBatch);
  dlc::protocol::Sealer sealer(test_key(), 42);
  dlc::server::DatagramSender sender(dlc::protocol::kDefaultMaxDatagram);
  const auto result =
      sender.send(sender_socket.native_handle(), to.data(), static_cast<socklen_t>(to.size()),
                  sealer, dlc::protocol::MessageType::plan_response, 99, chunks);
  CHECK(result.sent == chunks.size());
  CHECK(result.failed == 0);

  dlc::protocol::Opener opener(test_key());
  dlc::protocol::Reassembler reassembler;
  dlc::protocol::DropCounters drops;
  std::vector<std::uint8_t> buf(2000);
  std::optional<dlc::protocol::Message> done;
  for (std::size_t k = 0; k < chunks.size() && !done; ++k) {
    const std::size_t n = receiver.receive(boost::asio::buffer(buf));
    const auto d = opener.open(buf.data(), n, drops);
    REQUIRE(d);
    CHECK(d->header.sequence == k + 1);  // in order, one sequence number each
    done = reassembler.add(*d, std::chrono::steady_clock::now(), drops);
  }
  REQUIRE(done);
  CHECK(done->bytes == message);
  CHECK(done->request_id == 99);

  // Only the chunks named (a ChunkAck's missing list), with fresh sequence numbers.
  const std::vector<std::uint16_t> missing = {3, 150, 17};
  const auto again =
      sender.send(sender_socket.native_handle(), to.data(), static_cast<socklen_t>(to.size()),
                  sealer, dlc::protocol::MessageType::plan_response, 99, chunks, &missing);
  CHECK(again.sent == 3);
  for (const std::uint16_t index : missing) {
    const std::size_t n = receiver.receive(boost::asio::buffer(buf));
    const auto d = opener.open(buf.data(), n, drops);
    REQUIRE(d);
    CHECK(d->header.chunk_index == index);
    CHECK(d->header.chunk_count == chunks.size());
    CHECK(d->payload == chunks[index]);
  }
  CHECK(drops.total() == 0);
}
