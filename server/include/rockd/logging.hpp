// rockd/logging.hpp — spdlog set-up and the one access-log line per request, as text or JSON.
#pragma once

#include <httplib.h>

#include <cstdint>
#include <functional>
#include <string>

namespace rockd {

enum class LogFormat { text, json };

// Sets the default spdlog logger's level ("trace" … "off") and line format. False on a bad level.
bool setup_logging(const std::string& level, LogFormat format);

enum class LogLevel { info, warn, error, critical };

// A service event (start-up, shutdown, renderer state, failures), one well-formed line in either format.
void log_event(const std::string& message, LogLevel level = LogLevel::info);

// The access-log line of one request (method, path+query, status, body bytes sent, milliseconds,
// cache result, key), written when called with the number of the answer's bytes that never left
// (0: all did): a client that stops reading is logged with what it really got.
std::function<void(std::uint64_t unsent)> access_line(const httplib::Request& req, const httplib::Response& res,
                                                      double seconds);

}  // namespace rockd
