#include "dlc_client/request_log.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dlc::client {

std::uint64_t unix_time_us() {
  return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                        std::chrono::system_clock::now().time_since_epoch())
                                        .count());
}

void append_record(const std::string& path, const dlc::v1::RecordedRequest& record) {
  const std::string bytes = record.SerializeAsString();
  std::string out;
  std::uint64_t n = bytes.size();
  do {  // base-128 varint, low groups first
    std::uint8_t b = n & 0x7F;
    n >>= 7;
    if (n) b |= 0x80;
    out.push_back(static_cast<char>(b));
  } while (n);
  out += bytes;
  std::ofstream f(path, std::ios::binary | std::ios::app);
  if (!f) throw std::runtime_error("request log " + path + ": cannot be opened for appending");
  f.write(out.data(), static_cast<std::streamsize>(out.size()));
  f.flush();
  if (!f) throw std::runtime_error("request log " + path + ": write error");
}

std::vector<dlc::v1::RecordedRequest> read_records(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("request log " + path + ": cannot be opened for reading");
  std::ostringstream ss;
  ss << f.rdbuf();
  const std::string data = ss.str();
  std::vector<dlc::v1::RecordedRequest> out;
  std::size_t pos = 0;
  while (pos < data.size()) {
    std::uint64_t n = 0;
    int shift = 0;
    while (true) {
      if (pos >= data.size() || shift > 63)
        throw std::runtime_error("request log " + path + ": record " + std::to_string(out.size()) +
                                 " has a truncated length");
      const auto b = static_cast<std::uint8_t>(data[pos++]);
      n |= std::uint64_t{b & 0x7Fu} << shift;
      shift += 7;
      if (!(b & 0x80)) break;
    }
    if (n > data.size() - pos)
      throw std::runtime_error("request log " + path + ": record " + std::to_string(out.size()) +
                               " is truncated");
    dlc::v1::RecordedRequest r;
    if (!r.ParseFromArray(data.data() + pos, static_cast<int>(n)))
      throw std::runtime_error("request log " + path + ": record " + std::to_string(out.size()) +
                               " does not parse");
    pos += n;
    out.push_back(std::move(r));
  }
  return out;
}

std::string check_appendable_log(const std::string& option, const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) || std::filesystem::file_size(path, ec) == 0) return "";
  const std::string what = option + " " + path;
  if (!std::filesystem::is_regular_file(path, ec)) return what + " is not a regular file";
  // Protobuf parses many byte strings, so a record must also name a motion, as every recorded
  // request does.
  std::vector<dlc::v1::RecordedRequest> records;
  try {
    records = read_records(path);
  } catch (const std::exception& e) {
    return what + " is not a request log (" + e.what() + "); give a new file or a log " +
           "written by --record";
  }
  for (std::size_t i = 0; i < records.size(); ++i)
    if (!records[i].has_request() || records[i].request().motion().empty())
      return what + " is not a request log (record " + std::to_string(i) +
             " holds no request); give a new file or a log written by --record";
  return "";
}

}  // namespace dlc::client
