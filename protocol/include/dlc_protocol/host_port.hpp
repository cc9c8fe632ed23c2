#pragma once
// "HOST:PORT" as the command-line tools take a peer's address (--server, --listen, --target).

#include <cstdint>
#include <string>

namespace dlc::protocol {

// Splits at the last ':'; a host in brackets ("[::1]:7600") loses them. False when there is no
// host, or the port is not a decimal number in 1..65535.
bool parse_host_port(const std::string& text, std::string* host, std::uint16_t* port);

}  // namespace dlc::protocol
