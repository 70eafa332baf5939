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

namespace {
// The connection gate's figures (GatedServer::gate_stats).
template <class Metric>
void gate_metrics(const GateStats& g, const Metric& metric) {
  metric("rockd_connections_open", "gauge", "Client connections open.", std::to_string(g.open));
  metric("rockd_connections_waiting", "gauge", "Connections waiting in the gate for a complete request head.",
         std::to_string(g.waiting));
  metric("rockd_connections_waiting_bytes", "gauge", "Bytes of unfinished request heads held by the gate.",
         std::to_string(g.waiting_bytes));
  metric("rockd_connections_accepted_total", "counter", "Connections accepted.", std::to_string(g.accepted));
  metric("rockd_connections_refused_total", "counter", "Connections refused with 503 at --max-connections.",
         std::to_string(g.refused));
  metric("rockd_head_timeouts_total", "counter", "Request heads that did not arrive in time (408).",
         std::to_string(g.head_timeouts));
  metric("rockd_oversize_heads_total", "counter", "Request heads over the size limit (431).",
         std::to_string(g.oversize_heads));
  metric("rockd_malformed_heads_total", "counter",
         "Request heads refused by the strict HTTP/1.1 parser (400, 405, 501, 505; connection closed).",
         std::to_string(g.malformed_heads));
  metric("rockd_connections_writing", "gauge", "Answers the gate is writing to clients that read slowly.",
         std::to_string(g.writing));
  metric("rockd_write_timeouts_total", "counter", "Clients dropped for taking no byte for --write-timeout.",
         std::to_string(g.write_timeouts));
  metric("rockd_gate_inline_total", "counter", "Requests answered on the gate's thread (cached hits, no worker).",
         std::to_string(g.served_inline));
  metric("rockd_gate_deferred_total", "counter", "Requests tried on the gate's thread, then handed to a worker.",
         std::to_string(g.deferred));
}
}  // namespace

std::string Metrics::prometheus_text(const Snapshot& s) const {
  std::string out;
  auto metric = [&](const char* name, const char* type, const char* help, const std::string& value) {
    out +=
        std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " " + type + "\n" + name + " " + value + "\n";
  };
  out +=
      "# HELP rockd_requests_total HTTP requests answered, by route and status.\n# TYPE rockd_requests_total counter\n";
  {
    std::lock_guard lock(mutex_);
    for (const auto& [k, v] : requests_)
      out += "rockd_requests_total{route=\"" + k.first + "\",status=\"" + std::to_string(k.second) + "\"} " +
             std::to_string(v) + "\n";
    out +=
        "# HELP rockd_request_duration_seconds Time from routing to the last byte handed to the socket.\n"
        "# TYPE rockd_request_duration_seconds histogram\n";
    for (const auto& [route, h] : latency_) h.write(out, "rockd_request_duration_seconds", "route=\"" + route + "\"");
  }
  out +=
      "# HELP rockd_generation_duration_seconds Time to generate and encode one body on a cache miss.\n"
      "# TYPE rockd_generation_duration_seconds histogram\n";
  generation_seconds_.write(out, "rockd_generation_duration_seconds", "");
  metric("rockd_generations_total", "counter", "Bodies generated (cache misses that did the work).",
         std::to_string(generations_.load()));
  metric("rockd_rejected_total", "counter", "Requests answered 503 because the generation queue was full.",
         std::to_string(rejected_.load()));
  // The body cache keeps its plain names; the preview and mesh caches carry a prefix.
  auto cache = [&](const std::string& prefix, const char* what, const CacheStats& c) {
    const std::string w = what;
    metric(("rockd_" + prefix + "hits_total").c_str(), "counter", (w + " cache hits.").c_str(), std::to_string(c.hits));
    metric(("rockd_" + prefix + "misses_total").c_str(), "counter", (w + " cache misses.").c_str(),
           std::to_string(c.misses));
    metric(("rockd_" + prefix + "evictions_total").c_str(), "counter", (w + " cache evictions.").c_str(),
           std::to_string(c.evictions));
    metric(("rockd_" + prefix + "entries").c_str(), "gauge", (w + " cache entries.").c_str(),
           std::to_string(c.entries));
    metric(("rockd_" + prefix + "bytes").c_str(), "gauge", (w + " cache bytes held.").c_str(), std::to_string(c.bytes));
    metric(("rockd_" + prefix + "capacity_bytes").c_str(), "gauge", (w + " cache capacity.").c_str(),
           std::to_string(c.capacity));
  };
  cache("cache_", "Body (GLB, glTF, OBJ, JSON)", s.bodies);
  cache("preview_cache_", "Preview (PNG)", s.previews);
  cache("mesh_cache_", "Generated-mesh", s.meshes);
  cache("occlusion_cache_", "Ambient-occlusion", s.occlusions);
  metric("rockd_resident_memory_bytes", "gauge", "Resident memory of the process (/proc/self/statm).",
         std::to_string(s.resident_bytes));
  metric("rockd_anonymous_memory_bytes", "gauge", "Anonymous resident memory (heap, stacks; no library code).",
         std::to_string(s.anonymous_bytes));
  metric("rockd_memory_budget_bytes", "gauge", "--memory-mb in bytes.", std::to_string(s.budget_bytes));
  metric("rockd_malloc_trims_total", "counter", "Times freed heap memory was handed back to keep within budget.",
         std::to_string(trims_.load()));
  if (s.gate) gate_metrics(*s.gate, metric);
  metric("rockd_inflight_generations", "gauge", "Generations running now.", std::to_string(s.inflight));
  metric("rockd_queued_generations", "gauge", "Requests waiting for a generation slot.", std::to_string(s.queued));
  metric("rockd_uptime_seconds", "gauge", "Seconds since start.", number(s.uptime_seconds));
  return out;
}

}  // namespace rockd
