#include "rockd/lru_cache.hpp"

namespace rockd {

BodyPtr LruCache::get(const std::string& key) {
  std::lock_guard lock(mutex_);
  const auto it = index_.find(key);
  if (it == index_.end()) {
    ++misses_;
    return nullptr;
  }
  ++hits_;
  order_.splice(order_.begin(), order_, it->second);
  return it->second->second;
}

void LruCache::put(const std::string& key, BodyPtr body) {
  const std::size_t c = cost(key, body);
  std::lock_guard lock(mutex_);
  if (const auto it = index_.find(key); it != index_.end()) {
    bytes_ -= cost(key, it->second->second);
    order_.erase(it->second);
    index_.erase(it);
  }
  if (c > capacity_) return;
  order_.emplace_front(key, std::move(body));
  index_.emplace(key, order_.begin());
  bytes_ += c;
  while (bytes_ > capacity_) {
    const Entry& last = order_.back();
    bytes_ -= cost(last.first, last.second);
    index_.erase(last.first);
    order_.pop_back();
    ++evictions_;
  }
}

LruCache::Stats LruCache::stats() const {
  std::lock_guard lock(mutex_);
  return {index_.size(), bytes_, capacity_, hits_, misses_, evictions_};
}

}  // namespace rockd
