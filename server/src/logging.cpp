#include "rockd/logging.hpp"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

namespace rockd {
namespace {
LogFormat g_format = LogFormat::text;

std::string body_bytes(const httplib::Response& res) {
  if (res.has_header("Content-Length")) return res.get_header_value("Content-Length");
  return std::to_string(res.body.size());
}
}  // namespace

bool setup_logging(const std::string& level, LogFormat format) {
  const auto lvl = spdlog::level::from_str(level);
  if (lvl == spdlog::level::off && level != "off") return false;
  auto logger = spdlog::stdout_logger_mt("rockd");
  spdlog::set_default_logger(logger);
  spdlog::set_level(lvl);
  g_format = format;
  if (format == LogFormat::json)
    spdlog::set_pattern(R"({"time":"%Y-%m-%dT%H:%M:%S.%eZ","level":"%l",%v})", spdlog::pattern_time_type::utc);
  else
    spdlog::set_pattern("%Y-%m-%dT%H:%M:%S.%eZ %l %v", spdlog::pattern_time_type::utc);
  spdlog::flush_every(std::chrono::seconds(1));
  return true;
}

void log_event(const std::string& message, LogLevel level) {
  const auto spd = level == LogLevel::critical ? spdlog::level::critical
                   : level == LogLevel::error  ? spdlog::level::err
                   : level == LogLevel::warn   ? spdlog::level::warn
                                               : spdlog::level::info;
  if (g_format == LogFormat::json)
    spdlog::log(spd, "\"msg\":{}",
                nlohmann::json(message).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  else
    spdlog::log(spd, "{}", message);
}

void log_access(const httplib::Request& req, const httplib::Response& res, double seconds) {
  // The target is the client's bytes: cut it short and never let it break the line.
  std::string target = req.target.substr(0, 512);
  const std::string cache = res.get_header_value("X-Cache");
  const std::string key = res.get_header_value("X-Rock-Key");
  if (g_format == LogFormat::json) {
    const nlohmann::json j = {
        {"method", req.method}, {"target", target}, {"status", res.status}, {"bytes", std::stoull(body_bytes(res))},
        {"ms", seconds * 1000}, {"cache", cache},   {"key", key},           {"remote", req.remote_addr}};
    const std::string s = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    spdlog::info("\"msg\":\"request\",{}", s.substr(1, s.size() - 2));
  } else {
    for (char& c : target)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    spdlog::info("{} {} {} {}B {:.2f}ms {} {}", req.method, target, res.status, body_bytes(res), seconds * 1000,
                 cache.empty() ? "-" : cache, key.empty() ? "-" : key);
  }
}

}  // namespace rockd
