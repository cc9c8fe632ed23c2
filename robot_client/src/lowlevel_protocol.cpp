#include "dlc_robot/lowlevel_protocol.hpp"

#include <cmath>
#include <cstring>

namespace dlc::robot::lowlevel {
namespace {

// Little-endian writer and reader over a byte buffer, whatever the host's byte order.
class Writer {
 public:
  explicit Writer(std::uint8_t* p) : p_(p) {}
  void u8(std::uint8_t v) { p_[n_++] = v; }
  void u16(std::uint16_t v) {
    for (int i = 0; i < 2; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void f64(double v) {
    std::uint64_t bits;
    static_assert(sizeof bits == sizeof v, "IEEE 754 binary64 expected");
    std::memcpy(&bits, &v, sizeof bits);
    u64(bits);
  }
  template <std::size_t N>
  void f64s(const std::array<double, N>& a) {
    for (const double v : a) f64(v);
  }
  std::size_t size() const { return n_; }

 private:
  std::uint8_t* p_;
  std::size_t n_ = 0;
};

class Reader {
 public:
  explicit Reader(const std::uint8_t* p) : p_(p) {}
  std::uint8_t u8() { return p_[n_++]; }
  std::uint16_t u16() {
    std::uint16_t v = 0;
    for (int i = 0; i < 2; ++i) v |= static_cast<std::uint16_t>(u8() << (8 * i));
    return v;
  }
  std::uint32_t u32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(u8()) << (8 * i);
    return v;
  }
  std::uint64_t u64() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(u8()) << (8 * i);
    return v;
  }
  double f64() {
    const std::uint64_t bits = u64();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    finite_ = finite_ && std::isfinite(v);
    return v;
  }
  template <std::size_t N>
  void f64s(std::array<double, N>* a) {
    for (double& v : *a) v = f64();
  }
  bool all_finite() const { return finite_; }

 private:
  const std::uint8_t* p_;
  std::size_t n_ = 0;
  bool finite_ = true;
};

void header(Writer& w, MessageType type, std::uint32_t seq, std::size_t payload) {
  for (const std::uint8_t b : kMagic) w.u8(b);
  w.u8(kVersion);
  w.u8(static_cast<std::uint8_t>(type));
  w.u16(static_cast<std::uint16_t>(kHeaderSize));
  w.u32(seq);
  w.u16(static_cast<std::uint16_t>(payload));
  w.u16(0);
}

std::size_t payload_size_of(MessageType t) {
  switch (t) {
    case MessageType::hello:
      return kHelloPayloadSize;
    case MessageType::sensors:
      return kSensorsPayloadSize;
    case MessageType::command:
      return kCommandPayloadSize;
    case MessageType::truth:
      return kTruthPayloadSize;
  }
  return 0;
}

}  // namespace

const char* to_string(DecodeError e) {
  switch (e) {
    case DecodeError::ok:
      return "ok";
    case DecodeError::too_short:
      return "shorter than a header";
    case DecodeError::bad_magic:
      return "bad magic";
    case DecodeError::bad_version:
      return "unknown version";
    case DecodeError::bad_header_size:
      return "bad header size";
    case DecodeError::unknown_type:
      return "unknown message type";
    case DecodeError::bad_payload_size:
      return "bad payload size";
    case DecodeError::bad_reserved:
      return "reserved field not 0";
    case DecodeError::not_finite:
      return "non-finite value";
    case DecodeError::bad_gain:
      return "gain out of range";
  }
  return "?";
}

std::size_t encode_hello(std::uint32_t seq, Buffer* buf) {
  Writer w(buf->data());
  header(w, MessageType::hello, seq, kHelloPayloadSize);
  return w.size();
}

std::size_t encode_sensors(const SensorsMessage& m, Buffer* buf) {
  Writer w(buf->data());
  header(w, MessageType::sensors, m.seq, kSensorsPayloadSize);
  w.u32(m.ack);
  w.u32(m.flags);
  w.u64(m.tick);
  const SensorData& s = m.data;
  w.f64(s.time);
  w.f64s(s.q);
  w.f64s(s.qd);
  w.f64s(s.tau_est);
  w.f64s(s.quat);
  w.f64s(s.rpy);
  w.f64s(s.gyro);
  w.f64s(s.accel);
  return w.size();
}

std::size_t encode_command(const CommandMessage& m, Buffer* buf) {
  Writer w(buf->data());
  header(w, MessageType::command, m.seq, kCommandPayloadSize);
  w.u32(m.ack);
  w.u32(m.flags);
  const MotorCommand& c = m.command;
  w.f64s(c.q_des);
  w.f64s(c.qd_des);
  w.f64s(c.kp);
  w.f64s(c.kd);
  w.f64s(c.tau_ff);
  return w.size();
}

std::size_t encode_truth(const TruthMessage& m, Buffer* buf) {
  Writer w(buf->data());
  header(w, MessageType::truth, m.seq, kTruthPayloadSize);
  w.u64(m.tick);
  w.f64(m.time);
  w.f64s(m.pos);
  w.f64s(m.vel);
  w.f64s(m.rpy);
  return w.size();
}

DecodeError decode(const std::uint8_t* data, std::size_t size, Message* out) {
  if (!data || size < kHeaderSize) return DecodeError::too_short;
  Reader r(data);
  for (const std::uint8_t b : kMagic)
    if (r.u8() != b) return DecodeError::bad_magic;
  if (r.u8() != kVersion) return DecodeError::bad_version;
  const std::uint8_t type = r.u8();
  if (r.u16() != kHeaderSize) return DecodeError::bad_header_size;
  if (type < 1 || type > 4) return DecodeError::unknown_type;
  const auto t = static_cast<MessageType>(type);
  const std::uint32_t seq = r.u32();
  const std::uint16_t payload = r.u16();
  const std::uint16_t reserved = r.u16();
  if (payload != payload_size_of(t) || size != kHeaderSize + payload)
    return DecodeError::bad_payload_size;
  if (reserved != 0) return DecodeError::bad_reserved;
  if (t == MessageType::hello) {
    out->type = t;
    out->seq = seq;
    return DecodeError::ok;
  }
  if (t == MessageType::sensors) {
    SensorsMessage m;
    m.seq = seq;
    m.ack = r.u32();
    m.flags = r.u32();
    m.tick = r.u64();
    SensorData& s = m.data;
    s.time = r.f64();
    r.f64s(&s.q);
    r.f64s(&s.qd);
    r.f64s(&s.tau_est);
    r.f64s(&s.quat);
    r.f64s(&s.rpy);
    r.f64s(&s.gyro);
    r.f64s(&s.accel);
    if (m.flags & ~(kFlagDamping | kFlagLockstep)) return DecodeError::bad_reserved;
    if (!r.all_finite()) return DecodeError::not_finite;
    out->type = t;
    out->seq = seq;
    out->sensors = m;
    return DecodeError::ok;
  }
  if (t == MessageType::truth) {
    TruthMessage m;
    m.seq = seq;
    m.tick = r.u64();
    m.time = r.f64();
    r.f64s(&m.pos);
    r.f64s(&m.vel);
    r.f64s(&m.rpy);
    if (!r.all_finite()) return DecodeError::not_finite;
    out->type = t;
    out->seq = seq;
    out->truth = m;
    return DecodeError::ok;
  }
  CommandMessage m;
  m.seq = seq;
  m.ack = r.u32();
  m.flags = r.u32();
  MotorCommand& c = m.command;
  r.f64s(&c.q_des);
  r.f64s(&c.qd_des);
  r.f64s(&c.kp);
  r.f64s(&c.kd);
  r.f64s(&c.tau_ff);
  if (m.flags != 0) return DecodeError::bad_reserved;
  if (!r.all_finite()) return DecodeError::not_finite;
  for (int i = 0; i < kJoints; ++i)
    if (c.kp[i] < 0 || c.kp[i] > kMaxGain || c.kd[i] < 0 || c.kd[i] > kMaxGain)
      return DecodeError::bad_gain;
  out->type = t;
  out->seq = seq;
  out->command = m;
  return DecodeError::ok;
}

DecodeError Counters::decode_counted(const std::uint8_t* data, std::size_t size, Message* out) {
  ++received;
  const DecodeError e = decode(data, size, out);
  if (e != DecodeError::ok) {
    ++malformed;
    ++by_error[static_cast<int>(e)];
  }
  return e;
}

}  // namespace dlc::robot::lowlevel
