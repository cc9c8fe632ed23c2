#pragma once
// The byte formats of the fuzz targets: FuzzInput reads structured values from the fuzzer's bytes
// (every read succeeds: past the end it yields zeros, so any byte string is a valid input), and
// FuzzOutput writes the same values, for the seed-corpus generator. Also the invariant check that
// aborts (so that libFuzzer and the corpus replay driver report the input).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace dlc_fuzz {

// Aborts with the message when an invariant does not hold: libFuzzer saves the input as a crash,
// the replay driver (ctest) fails.
#define DLC_FUZZ_CHECK(condition, message)                                                       \
  do {                                                                                           \
    if (!(condition)) {                                                                          \
      std::fprintf(stderr, "fuzz invariant violated at %s:%d: %s\n  (%s)\n", __FILE__, __LINE__, \
                   std::string(message).c_str(), #condition);                                    \
      std::abort();                                                                              \
    }                                                                                            \
  } while (0)

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return pos_ >= size_; }
  std::size_t remaining() const { return empty() ? 0 : size_ - pos_; }

  std::uint8_t u8() { return empty() ? 0 : data_[pos_++]; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(unsigned_of(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(unsigned_of(4)); }
  std::uint64_t u64() { return unsigned_of(8); }
  // A value in [lo, hi] from 4 bytes (lo when the input is exhausted).
  std::size_t in_range(std::size_t lo, std::size_t hi) {
    if (hi <= lo) return lo;
    return lo + static_cast<std::size_t>(u32() % (hi - lo + 1));
  }
  // Up to n bytes (fewer at the end of the input).
  std::string bytes(std::size_t n) {
    const std::size_t k = n < remaining() ? n : remaining();
    std::string s(reinterpret_cast<const char*>(data_ + pos_), k);
    pos_ += k;
    return s;
  }
  // A length-prefixed byte string (2-byte big-endian length), as FuzzOutput::blob writes it.
  std::string blob() { return bytes(u16()); }

 private:
  std::uint64_t unsigned_of(int n) {  // big-endian
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v = (v << 8) | u8();
    return v;
  }
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

class FuzzOutput {
 public:
  FuzzOutput& u8(std::uint8_t v) {
    out_ += static_cast<char>(v);
    return *this;
  }
  FuzzOutput& u16(std::uint16_t v) { return unsigned_of(v, 2); }
  FuzzOutput& u32(std::uint32_t v) { return unsigned_of(v, 4); }
  FuzzOutput& u64(std::uint64_t v) { return unsigned_of(v, 8); }
  // The 4 bytes that FuzzInput::in_range(lo, hi) reads back as value (lo <= value <= hi).
  FuzzOutput& in_range(std::size_t lo, std::size_t value) {
    return u32(static_cast<std::uint32_t>(value - lo));
  }
  FuzzOutput& bytes(const std::string& s) {
    out_ += s;
    return *this;
  }
  FuzzOutput& blob(const std::string& s) {
    u16(static_cast<std::uint16_t>(s.size()));
    out_ += s.substr(0, 0xFFFF);
    return *this;
  }
  const std::string& str() const { return out_; }

 private:
  FuzzOutput& unsigned_of(std::uint64_t v, int n) {
    for (int i = n - 1; i >= 0; --i) out_ += static_cast<char>((v >> (8 * i)) & 0xFF);
    return *this;
  }
  std::string out_;
};

}  // namespace dlc_fuzz
