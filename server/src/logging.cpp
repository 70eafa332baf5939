#include "rockd/logging.hpp"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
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

std::function<void(std::uint64_t unsent)> access_line(const httplib::Request& req, const httplib::Response& res,
                                                      double seconds) {
  // The target is the client's bytes: cut it short and never let it break the line.
  std::string target = req.target.substr(0, 512);
  const std::uint64_t body = req.method == "HEAD" ? 0 : std::stoull("0" + body_bytes(res));
  // Milliseconds until the last byte left (or the client stopped): the answer's time as its
  // client lived it, slow readers included.
  return [method = req.method, target = std::move(target), status = res.status, body, seconds,
          processed = std::chrono::steady_clock::now(), cache = res.get_header_value("X-Cache"),
          key = res.get_header_value("X-Rock-Key"), remote = req.remote_addr](std::uint64_t unsent) mutable {
    if (spdlog::default_logger_raw() == nullptr) return;  // after spdlog::shutdown()
    // The answer's tail is its body: what was never sent came off the body's end.
    const std::uint64_t bytes = body - std::min(body, unsent);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - processed).count();
    if (g_format == LogFormat::json) {
      const nlohmann::json j = {{"method", method}, {"target", target},     {"status", status},
                                {"bytes", bytes},   {"ms", seconds * 1000}, {"cache", cache},
                                {"key", key},       {"remote", remote},     {"complete", unsent == 0}};
      const std::string s = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
      spdlog::info("\"msg\":\"request\",{}", s.substr(1, s.size() - 2));
    } else {
      for (char& c : target)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
      spdlog::info("{} {} {} {}B{} {:.2f}ms {} {}", method, target, status, bytes, unsent == 0 ? "" : " (cut short)",
                   seconds * 1000, cache.empty() ? "-" : cache, key.empty() ? "-" : key);
    }
  };
}

}  // namespace rockd
