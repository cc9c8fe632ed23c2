#pragma once
// The low-level protocol: RobotIO over loopback UDP between the robot program (SimRobotIO) and the
// robot side (`dlc_sim serve`). docs/lowlevel-protocol.md is its specification. It runs between
// processes of one computer only, so it has no authentication and no encryption (the planner's
// protocol, protocol/, has both); a datagram that does not decode is counted and dropped.
//
// Every datagram: a 16-byte header, then the payload of its type. Little-endian throughout.
//   offset size  field
//   0      4     magic 'D' 'L' 'L' 'P' (the bytes 0x44 0x4C 0x4C 0x50)
//   4      1     version (kVersion)
//   5      1     type (MessageType)
//   6      2     header size (16)
//   8      4     sequence number: the sender's count of its datagrams, from 1, wraps
//   12     2     payload size (bytes after the header; fixed per type)
//   14     2     reserved, 0
#include <array>
#include <cstddef>
#include <cstdint>

#include "dlc_robot/controller.hpp"
#include "dlc_robot/robot_io.hpp"

namespace dlc::robot::lowlevel {

constexpr std::array<std::uint8_t, 4> kMagic{0x44, 0x4C, 0x4C, 0x50};  // "DLLP"
constexpr std::uint8_t kVersion = 1;
constexpr std::size_t kHeaderSize = 16;

enum class MessageType : std::uint8_t {
  hello = 1,    // client → robot: "send the sensors to me" (empty payload)
  sensors = 2,  // robot → client: one sensor sample
  command = 3,  // client → robot: one motor command
  // robot → client, simulator only: the ground truth of the instant of the sensors datagram it
  // follows (same tick), for comparing an estimator with it. A real robot has none; a controller
  // must never read it.
  truth = 4,
};

// Payload sizes: u32 fields, then f64 fields (see the .md for the order).
constexpr std::size_t kHelloPayloadSize = 0;
constexpr std::size_t kSensorsPayloadSize = 4 + 4 + 8 + 8 * (1 + 12 * 3 + 4 + 3 + 3 + 3);  // 416
constexpr std::size_t kCommandPayloadSize = 4 + 4 + 8 * 5 * 12;                            // 488
constexpr std::size_t kTruthPayloadSize = 8 + 8 * (1 + 3 + 3 + 3);                         // 88
constexpr std::size_t kMaxDatagramSize = kHeaderSize + kCommandPayloadSize;

// Sensor flags (SensorsMessage::flags).
constexpr std::uint32_t kFlagDamping = 1u << 0;   // the motor side applies its fallback damping
constexpr std::uint32_t kFlagLockstep = 1u << 1;  // the robot side is the simulator in lock-step

struct SensorsMessage {
  std::uint32_t seq = 0;
  std::uint32_t ack = 0;    // seq of the newest command applied so far (0: none yet)
  std::uint32_t flags = 0;  // kFlag*
  std::uint64_t tick = 0;   // control ticks of the robot side since it started
  SensorData data;
};

struct CommandMessage {
  std::uint32_t seq = 0;
  std::uint32_t ack = 0;    // seq of the sensor sample this command answers (0: none)
  std::uint32_t flags = 0;  // 0 (reserved)
  MotorCommand command;
};

// The simulator's ground truth of one sample's instant: the trunk origin (world frame).
struct TruthMessage {
  std::uint32_t seq = 0;
  std::uint64_t tick = 0;  // the tick of the sensors datagram it belongs to
  double time = 0;         // s, as that sample's
  std::array<double, 3> pos{}, vel{}, rpy{};
};

enum class DecodeError {
  ok,
  too_short,  // shorter than a header
  bad_magic,
  bad_version,
  bad_header_size,
  unknown_type,
  bad_payload_size,  // not the size of its type, or not the datagram's remaining size
  bad_reserved,      // reserved bytes or flags not 0
  not_finite,        // a NaN or an infinity
  bad_gain,          // a command gain outside [0, kMaxGain]
};
constexpr int kDecodeErrorCount = 10;
const char* to_string(DecodeError e);

struct Message {
  MessageType type = MessageType::hello;
  std::uint32_t seq = 0;
  SensorsMessage sensors;  // when type == sensors
  CommandMessage command;  // when type == command
  TruthMessage truth;      // when type == truth
};

using Buffer = std::array<std::uint8_t, kMaxDatagramSize>;

// Each returns the datagram's size in buf.
std::size_t encode_hello(std::uint32_t seq, Buffer* buf);
std::size_t encode_sensors(const SensorsMessage& m, Buffer* buf);
std::size_t encode_command(const CommandMessage& m, Buffer* buf);
std::size_t encode_truth(const TruthMessage& m, Buffer* buf);

// Never throws, reads at most size bytes. On ok, *out holds the message (its other member is left
// as it was).
DecodeError decode(const std::uint8_t* data, std::size_t size, Message* out);

// Datagrams a receiver saw, by outcome.
struct Counters {
  std::uint64_t received = 0;   // every datagram
  std::uint64_t malformed = 0;  // decode() != ok
  std::array<std::uint64_t, kDecodeErrorCount> by_error{};
  // Decodes `size` bytes, counts the outcome and returns it.
  DecodeError decode_counted(const std::uint8_t* data, std::size_t size, Message* out);
};

// a is newer than b in sequence-number order (wrap-around safe: within 2^31).
inline bool seq_newer(std::uint32_t a, std::uint32_t b) {
  return static_cast<std::int32_t>(a - b) > 0;
}

}  // namespace dlc::robot::lowlevel
