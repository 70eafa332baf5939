// rockd/logging.hpp — spdlog set-up and the one access-log line per request, as text or JSON.
#pragma once

#include <httplib.h>

#include <string>

namespace rockd {

enum class LogFormat { text, json };

// Sets the default spdlog logger's level ("trace" … "off") and line format. False on a bad level.
bool setup_logging(const std::string& level, LogFormat format);

enum class LogLevel { info, warn, error, critical };

// A service event (start-up, shutdown, renderer state, failures), one well-formed line in either format.
void log_event(const std::string& message, LogLevel level = LogLevel::info);

// method, path+query, status, bytes, milliseconds, cache result, key.
void log_access(const httplib::Request& req, const httplib::Response& res, double seconds);

}  // namespace rockd
