// rockd/lru_cache.hpp — in-memory LRU caches of immutable values, bounded in bytes.
//
// Values are shared_ptr<const T>: a hit hands out a reference and copies nothing, and an
// eviction only drops the cache's reference, so a body that is being sent stays alive until the
// last response using it is done. Thread-safe; every operation is O(1) under one mutex.
#pragma once

#include <atomic>
#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "rock/mesh.hpp"

namespace rockd {

// A finished response body and what the headers say about it.
struct Body {
  std::string bytes;
  std::string content_type;
  std::string etag;      // with quotes, e.g. "\"0123456789abcdef.glb\""
  std::string encoding;  // "" or "gzip"
  std::string key;       // the rock's canonical key (16 hex digits)
  std::string filename;  // for Content-Disposition

  Body() = default;
  Body(const Body&) = delete;
  Body& operator=(const Body&) = delete;
  ~Body() { live_bytes() -= counted_; }
  // Counts the finished body among the live ones (once; before it is shared).
  void account() const;
  // Bytes of every accounted Body still alive, in a cache or not. What is alive but in no cache
  // is kept by the connections still sending it (a slow reader of an evicted rock): memory the
  // caches' shares do not hold, so the work reserve does (RockService::bodies_outside_caches).
  static std::atomic<std::size_t>& live_bytes() {
    static std::atomic<std::size_t> bytes{0};
    return bytes;
  }

 private:
  mutable std::size_t counted_ = 0;
};
using BodyPtr = std::shared_ptr<const Body>;

// What an entry holds in memory: capacities, not sizes (an encoder's buffer may be larger than its
// bytes), so that the caches' byte counts add up to what the process really keeps.
inline std::size_t size_in_bytes(const Body& b) {
  return sizeof(Body) + b.bytes.capacity() + b.content_type.capacity() + b.etag.capacity() + b.encoding.capacity() +
         b.key.capacity() + b.filename.capacity() + 64;
}

inline void Body::account() const {
  if (counted_ != 0) return;
  counted_ = size_in_bytes(*this);
  live_bytes() += counted_;
}
inline std::size_t size_in_bytes(const rock::Mesh& m) {
  return sizeof(rock::Mesh) + m.positions.capacity() * sizeof(rock::Vec3) +
         m.triangles.capacity() * sizeof(rock::Triangle) + m.creases.capacity() * sizeof(rock::Edge) + 64;
}

inline std::size_t size_in_bytes(const std::vector<float>& v) { return v.capacity() * sizeof(float) + 64; }

struct CacheStats {
  std::size_t entries, bytes, capacity;
  std::uint64_t hits, misses, evictions;
};

template <class T>
class LruCache {
 public:
  using Ptr = std::shared_ptr<const T>;
  explicit LruCache(std::size_t capacity_bytes) : capacity_(capacity_bytes) {}

  Ptr get(const std::string& key) {
    std::lock_guard lock(mutex_);
    const auto it = index_.find(key);
    if (it == index_.end()) {
      ++misses_;
      return nullptr;
    }
    ++hits_;
    order_.splice(order_.begin(), order_, it->second);
    return it->second->value;
  }

  // Inserts (or replaces) and evicts least recently used entries until within capacity. A value
  // larger than the whole capacity is not cached at all.
  void put(const std::string& key, Ptr value) {
    const std::size_t cost = size_in_bytes(*value) + key.size();
    std::lock_guard lock(mutex_);
    if (const auto it = index_.find(key); it != index_.end()) {
      bytes_ -= it->second->cost;
      order_.erase(it->second);
      index_.erase(it);
    }
    if (cost > capacity_) return;
    order_.push_front({key, std::move(value), cost});
    index_.emplace(key, order_.begin());
    bytes_ += cost;
    while (bytes_ > capacity_) {
      bytes_ -= order_.back().cost;
      index_.erase(order_.back().key);
      order_.pop_back();
      ++evictions_;
    }
  }

  CacheStats stats() const {
    std::lock_guard lock(mutex_);
    return {index_.size(), bytes_, capacity_, hits_, misses_, evictions_};
  }

 private:
  struct Entry {
    std::string key;
    Ptr value;
    std::size_t cost;
  };
  mutable std::mutex mutex_;
  std::size_t capacity_;
  std::size_t bytes_ = 0;
  std::uint64_t hits_ = 0, misses_ = 0, evictions_ = 0;
  std::list<Entry> order_;  // most recently used first
  std::unordered_map<std::string, typename std::list<Entry>::iterator> index_;
};

}  // namespace rockd
