// rockd/admission.hpp — bounds the work in progress: at most `max_inflight` generations run at
// once, their estimated transient memory together within `work_bytes` (the memory budget's work
// reserve; one piece of work larger than that runs only alone), at most `max_queue` wait for a
// slot, and nobody waits past a deadline. The caller that gets no slot answers 503 with
// Retry-After; cached responses never pass through here.
//
// Memory the work reserve holds besides the work in flight (`outside`, e.g. bodies the caches have
// evicted that slow readers are still being sent) counts as work in progress: new work waits
// until it has gone, re-checked every 50 ms, since nobody signals it.
//
// A slot covers everything its holder does: a thread that holds one and asks again (an encoder
// that needs the mesh generated first) gets a nested slot at once, so work never waits on itself.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>

namespace rockd {

class Admission {
 public:
  Admission(std::size_t max_inflight, std::size_t max_queue, std::size_t work_bytes = SIZE_MAX,
            std::function<std::size_t()> outside = {})
      : max_inflight_(max_inflight), max_queue_(max_queue), work_bytes_(work_bytes), outside_(std::move(outside)) {}

  // A held slot (or a nested one); releases on destruction.
  class Slot {
   public:
    Slot() = default;
    Slot(Admission* a, std::size_t bytes, bool nested) : a_(a), bytes_(bytes), nested_(nested) {
      if (a_) ++t_depth;
    }
    Slot(Slot&& o) noexcept : a_(o.a_), bytes_(o.bytes_), nested_(o.nested_) {
      o.a_ = nullptr;
      o.nested_ = false;
    }
    Slot& operator=(Slot&& o) noexcept {
      std::swap(a_, o.a_);
      std::swap(bytes_, o.bytes_);
      std::swap(nested_, o.nested_);
      return *this;
    }
    ~Slot() {
      if (a_) {
        --t_depth;
        a_->release(bytes_);
      }
    }
    explicit operator bool() const { return a_ != nullptr || nested_; }

   private:
    Admission* a_ = nullptr;
    std::size_t bytes_ = 0;
    bool nested_ = false;
  };

  // A slot for work that needs about `bytes` of transient memory.
  Slot acquire(std::chrono::milliseconds deadline, std::size_t bytes = 0) {
    if (t_depth > 0) return Slot(nullptr, 0, true);
    std::unique_lock lock(mutex_);
    // One piece larger than the reserve runs alone, and only while the reserve is mostly free.
    const auto fits = [&] {
      const std::size_t outside = outside_ ? outside_() : 0;
      return inflight_ < max_inflight_ &&
             ((inflight_ == 0 && outside <= work_bytes_ / 2) || bytes_in_use_ + outside + bytes <= work_bytes_);
    };
    if (!fits()) {
      if (queued_ >= max_queue_) return {};
      ++queued_;
      const auto end = std::chrono::steady_clock::now() + deadline;
      bool got = false;
      while (!(got = fits()) && std::chrono::steady_clock::now() < end)
        cv_.wait_until(lock, std::min(end, std::chrono::steady_clock::now() + std::chrono::milliseconds(50)));
      --queued_;
      if (!got) return {};
    }
    ++inflight_;
    bytes_in_use_ += bytes;
    return Slot(this, bytes, false);
  }

  std::size_t inflight() const {
    std::lock_guard lock(mutex_);
    return inflight_;
  }
  std::size_t queued() const {
    std::lock_guard lock(mutex_);
    return queued_;
  }
  // The memory the work in flight claimed (the sum of its estimates).
  std::size_t claimed_bytes() const {
    std::lock_guard lock(mutex_);
    return bytes_in_use_;
  }

 private:
  void release(std::size_t bytes) {
    {
      std::lock_guard lock(mutex_);
      --inflight_;
      bytes_in_use_ -= bytes;
    }
    cv_.notify_all();  // a large release may let several small ones in
  }
  static inline thread_local int t_depth = 0;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::size_t max_inflight_, max_queue_, work_bytes_;
  std::function<std::size_t()> outside_;
  std::size_t inflight_ = 0, queued_ = 0, bytes_in_use_ = 0;
};

}  // namespace rockd
