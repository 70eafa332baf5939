// rockd/admission.hpp — bounds the work in progress: at most `max_inflight` generations run at
// once, at most `max_queue` wait for a slot, and nobody waits past a deadline. The caller that
// gets no slot answers 503 with Retry-After; cached responses never pass through here.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>

namespace rockd {

class Admission {
 public:
  Admission(std::size_t max_inflight, std::size_t max_queue) : max_inflight_(max_inflight), max_queue_(max_queue) {}

  // A held slot; releases on destruction.
  class Slot {
   public:
    Slot() = default;
    explicit Slot(Admission* a) : a_(a) {}
    Slot(Slot&& o) noexcept : a_(o.a_) { o.a_ = nullptr; }
    Slot& operator=(Slot&& o) noexcept {
      std::swap(a_, o.a_);
      return *this;
    }
    ~Slot() {
      if (a_) a_->release();
    }
    explicit operator bool() const { return a_ != nullptr; }

   private:
    Admission* a_ = nullptr;
  };

  Slot acquire(std::chrono::milliseconds deadline) {
    std::unique_lock lock(mutex_);
    if (inflight_ < max_inflight_) {
      ++inflight_;
      return Slot(this);
    }
    if (queued_ >= max_queue_) return {};
    ++queued_;
    const bool got = cv_.wait_for(lock, deadline, [&] { return inflight_ < max_inflight_; });
    --queued_;
    if (!got) return {};
    ++inflight_;
    return Slot(this);
  }

  std::size_t inflight() const {
    std::lock_guard lock(mutex_);
    return inflight_;
  }
  std::size_t queued() const {
    std::lock_guard lock(mutex_);
    return queued_;
  }

 private:
  void release() {
    {
      std::lock_guard lock(mutex_);
      --inflight_;
    }
    cv_.notify_one();
  }
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::size_t max_inflight_, max_queue_;
  std::size_t inflight_ = 0, queued_ = 0;
};

}  // namespace rockd
