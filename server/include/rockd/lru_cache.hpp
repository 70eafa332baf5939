// rockd/lru_cache.hpp — an in-memory LRU of immutable response bodies, bounded in bytes.
//
// Values are shared_ptr<const Body>: a hit hands out a reference and copies nothing, and an
// eviction only drops the cache's reference, so a body that is being sent stays alive until the
// last response using it is done. Thread-safe; every operation is O(1) under one mutex.
#pragma once

#include <cstdint>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

namespace rockd {

// A finished response body and what the headers say about it.
struct Body {
  std::string bytes;
  std::string content_type;
  std::string etag;         // with quotes, e.g. "\"0123456789abcdef.glb\""
  std::string encoding;     // "" or "gzip"
  std::string key;          // the rock's canonical key (16 hex digits)
  std::string filename;     // for Content-Disposition
};
using BodyPtr = std::shared_ptr<const Body>;

class LruCache {
 public:
  explicit LruCache(std::size_t capacity_bytes) : capacity_(capacity_bytes) {}

  BodyPtr get(const std::string& key);
  // Inserts (or replaces) and evicts least recently used entries until within capacity. A body
  // larger than the whole capacity is not cached at all.
  void put(const std::string& key, BodyPtr body);

  struct Stats {
    std::size_t entries, bytes, capacity;
    std::uint64_t hits, misses, evictions;
  };
  Stats stats() const;

 private:
  using Entry = std::pair<std::string, BodyPtr>;
  static std::size_t cost(const std::string& key, const BodyPtr& b) { return b->bytes.size() + key.size() + 256; }

  mutable std::mutex mutex_;
  std::size_t capacity_;
  std::size_t bytes_ = 0;
  std::uint64_t hits_ = 0, misses_ = 0, evictions_ = 0;
  std::list<Entry> order_;  // most recently used first
  std::unordered_map<std::string, std::list<Entry>::iterator> index_;
};

}  // namespace rockd
