// rockd/metrics.hpp — counters and histograms, written in the Prometheus text format (0.0.4).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "rockd/gated_server.hpp"
#include "rockd/lru_cache.hpp"

namespace rockd {

// A histogram with fixed bucket bounds in seconds.
class Histogram {
 public:
  static constexpr std::array<double, 14> kBounds = {0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05,
                                                     0.1,    0.25,  0.5,    1,     2.5,  5,     10};
  void observe(double seconds);
  // Appends the _bucket, _sum and _count lines of `name` with the extra `labels` ("" or `a="b"`).
  void write(std::string& out, const std::string& name, const std::string& labels) const;

 private:
  mutable std::mutex mutex_;
  std::array<std::uint64_t, kBounds.size() + 1> counts_{};
  double sum_ = 0;
  std::uint64_t count_ = 0;
};

class Metrics {
 public:
  void count_request(const std::string& route, int status, double seconds);
  void count_generation(double seconds) {
    generations_.fetch_add(1);
    generation_seconds_.observe(seconds);
  }
  void count_rejected() { rejected_.fetch_add(1); }
  void count_trim() { trims_.fetch_add(1); }
  std::uint64_t generations() const { return generations_.load(); }

  // Gauges and cache figures come from their owners at scrape time.
  struct Snapshot {
    CacheStats bodies, previews, meshes, occlusions;
    std::size_t inflight, queued;
    double uptime_seconds;
    std::size_t resident_bytes = 0, anonymous_bytes = 0, budget_bytes = 0;
    std::optional<GateStats> gate;
  };
  std::string prometheus_text(const Snapshot& s) const;

 private:
  mutable std::mutex mutex_;
  std::map<std::pair<std::string, int>, std::uint64_t> requests_;
  std::map<std::string, Histogram> latency_;
  std::atomic<std::uint64_t> generations_{0}, rejected_{0}, trims_{0};
  Histogram generation_seconds_;
};

}  // namespace rockd
