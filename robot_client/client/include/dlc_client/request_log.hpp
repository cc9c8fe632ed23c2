#pragma once
// The request log of dlc_client --record: length-delimited RecordedRequest records
// (proto/README.md, "Request log").
#include <string>
#include <vector>

#include "dlc.pb.h"

namespace dlc::client {

// Appends one record; throws std::runtime_error on I/O errors.
void append_record(const std::string& path, const dlc::v1::RecordedRequest& record);
// Reads every record; throws std::runtime_error naming the file and record on a corrupt file.
std::vector<dlc::v1::RecordedRequest> read_records(const std::string& path);
// Empty when records may be appended to path: it does not exist yet, is empty, or is a request log
// (every record parses and names a motion). Otherwise why not, starting with "option path".
std::string check_appendable_log(const std::string& option, const std::string& path);
// Microseconds since the Unix epoch.
std::uint64_t unix_time_us();

}  // namespace dlc::client
