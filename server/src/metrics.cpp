#include "rockd/metrics.hpp"

#include <cstdio>

namespace rockd {
namespace {
std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
}  // namespace

void Histogram::observe(double seconds) {
  std::size_t i = 0;
  while (i < kBounds.size() && seconds > kBounds[i]) ++i;
  std::lock_guard lock(mutex_);
  ++counts_[i];
  sum_ += seconds;
  ++count_;
}

void Histogram::write(std::string& out, const std::string& name, const std::string& labels) const {
  std::lock_guard lock(mutex_);
  const std::string sep = labels.empty() ? "" : ",";
  std::uint64_t cumulative = 0;
  for (std::size_t i = 0; i < kBounds.size(); ++i) {
    cumulative += counts_[i];
    out += name + "_bucket{" + labels + sep + "le=\"" + number(kBounds[i]) + "\"} " + std::to_string(cumulative) + "\n";
  }
  cumulative += counts_[kBounds.size()];
  out += name + "_bucket{" + labels + sep + "le=\"+Inf\"} " + std::to_string(cumulative) + "\n";
  const std::string braces = labels.empty() ? "" : "{" + labels + "}";
  out += name + "_sum" + braces + " " + number(sum_) + "\n";
  out += name + "_count" + braces + " " + std::to_string(count_) + "\n";
}

void Metrics::count_request(const std::string& route, int status, double seconds) {
  std::lock_guard lock(mutex_);
  ++requests_[{route, status}];
  latency_[route].observe(seconds);
}

std::string Metrics::prometheus_text(const Snapshot& s) const {
  std::string out;
  auto metric = [&](const char* name, const char* type, const char* help, const std::string& value) {
    out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " " + type + "\n" + name + " " + value + "\n";
  };
  out += "# HELP rockd_requests_total HTTP requests answered, by route and status.\n# TYPE rockd_requests_total counter\n";
  {
    std::lock_guard lock(mutex_);
    for (const auto& [k, v] : requests_)
      out += "rockd_requests_total{route=\"" + k.first + "\",status=\"" + std::to_string(k.second) + "\"} " + std::to_string(v) + "\n";
    out += "# HELP rockd_request_duration_seconds Time from routing to the last byte handed to the socket.\n"
           "# TYPE rockd_request_duration_seconds histogram\n";
    for (const auto& [route, h] : latency_) h.write(out, "rockd_request_duration_seconds", "route=\"" + route + "\"");
  }
  out += "# HELP rockd_generation_duration_seconds Time to generate and encode one body on a cache miss.\n"
         "# TYPE rockd_generation_duration_seconds histogram\n";
  generation_seconds_.write(out, "rockd_generation_duration_seconds", "");
  metric("rockd_generations_total", "counter", "Bodies generated (cache misses that did the work).", std::to_string(generations_.load()));
  metric("rockd_rejected_total", "counter", "Requests answered 503 because the generation queue was full.", std::to_string(rejected_.load()));
  metric("rockd_cache_hits_total", "counter", "Mesh cache hits.", std::to_string(s.cache_hits));
  metric("rockd_cache_misses_total", "counter", "Mesh cache misses.", std::to_string(s.cache_misses));
  metric("rockd_cache_evictions_total", "counter", "Mesh cache evictions.", std::to_string(s.cache_evictions));
  metric("rockd_cache_entries", "gauge", "Bodies in the mesh cache.", std::to_string(s.cache_entries));
  metric("rockd_cache_bytes", "gauge", "Bytes held by the mesh cache.", std::to_string(s.cache_bytes));
  metric("rockd_cache_capacity_bytes", "gauge", "Capacity of the mesh cache (--cache-mb).", std::to_string(s.cache_capacity));
  metric("rockd_inflight_generations", "gauge", "Generations running now.", std::to_string(s.inflight));
  metric("rockd_queued_generations", "gauge", "Requests waiting for a generation slot.", std::to_string(s.queued));
  metric("rockd_uptime_seconds", "gauge", "Seconds since start.", number(s.uptime_seconds));
  return out;
}

}  // namespace rockd
