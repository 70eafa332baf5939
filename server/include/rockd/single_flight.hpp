// rockd/single_flight.hpp — concurrent requests for the same key do the work once.
//
// The first caller of run(key, work) becomes the leader and runs work(); callers that arrive
// while it runs wait for its result (up to a deadline) instead of starting their own.
#pragma once

#include <chrono>
#include <functional>
#include <future>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace rockd {

template <class T>
class SingleFlight {
 public:
  struct Outcome {
    std::optional<T> value;  // empty when the wait timed out
    bool leader = false;     // this call ran the work
  };

  Outcome run(const std::string& key, const std::function<T()>& work, std::chrono::milliseconds deadline) {
    std::shared_future<T> future;
    std::promise<T> promise;
    bool leader = false;
    {
      std::lock_guard lock(mutex_);
      auto it = flights_.find(key);
      if (it == flights_.end()) {
        future = promise.get_future().share();
        flights_.emplace(key, future);
        leader = true;
      } else {
        future = it->second;
      }
    }
    if (leader) {
      // work() reports failure as a value (T), so nothing may escape; if it does, the waiters
      // must still be released before the exception goes on.
      try {
        promise.set_value(work());
      } catch (...) {
        promise.set_exception(std::current_exception());
        forget(key);
        throw;
      }
      forget(key);
      return {future.get(), true};
    }
    if (future.wait_for(deadline) != std::future_status::ready) return {std::nullopt, false};
    return {future.get(), false};
  }

 private:
  void forget(const std::string& key) {
    std::lock_guard lock(mutex_);
    flights_.erase(key);
  }
  std::mutex mutex_;
  std::map<std::string, std::shared_future<T>> flights_;
};

}  // namespace rockd
