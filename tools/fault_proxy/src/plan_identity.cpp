#include "dlc_fault/plan_identity.hpp"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

namespace dlc::fault {

std::string plan_identity(const dlc::v1::PlanResponse& response) {
  dlc::v1::PlanResponse r = response;
  r.clear_request_id();
  if (r.has_summary()) {
    r.mutable_summary()->clear_solve_ms();
    r.mutable_summary()->clear_queue_ms();
    r.mutable_summary()->clear_server_ms();
  }
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream out(&stream);
    out.SetSerializationDeterministic(true);
    r.SerializeToCodedStream(&out);
  }
  return bytes;
}

}  // namespace dlc::fault
