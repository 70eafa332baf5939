// rockd/gated_server.hpp — an httplib::Server whose worker threads only ever see a request whose
// head has fully arrived and passed a strict HTTP/1.1 parser, and never wait for a slow reader.
//
// httplib serves each connection on one worker thread from accept to close: a client that sends
// half a request head, or nothing, holds that thread for the read timeout, and a few hundred such
// clients stop the service. Here accepted sockets are parked in one epoll thread (the gate)
// instead. The gate reads what arrives into the connection's own buffer; once it holds a complete
// head, the head is checked by rockd::http::parse_head (RFC 9112 framing: http_head.hpp) and
// replaced by its canonical form, and only then does httplib's own request processing (routing,
// handlers, the logger) run over it. httplib's stream ends with that head: no byte after it, a
// body least of all, is ever read as part of this request or taken for the next one. So:
//   - a head that fails the parser is answered by the gate (400, 405, 414, 431, 501, 505) and its
//     connection closed; so is every request that announced a body, after its answer;
//   - a head deadline: the whole head within `head_timeout` of the connection (or of the first
//     byte after a keep-alive wait), else 408 and close; idle keep-alive connections close after
//     `keep_alive_timeout`;
//   - a head size limit: more than `max_head_bytes` without an end is answered 431 (414 while the
//     request line alone is that long);
//   - a connection cap: beyond `max_connections` open, a new connection gets 503 and is closed.
// Every connection the gate closes after an answer lingers (reads and drops what the client still
// sends, for up to 2 s), so that the client reads its answer instead of a reset.
//
// Answers are written from one buffer per response (head and body in one send where they fit).
// What the socket does not take at once, the gate writes from its event loop as the client reads
// it, from the cached body itself (keep_until_sent): a slow reader holds a reference and a file
// descriptor, never a worker. `write_timeout` is the time the client may take no byte at all
// (nginx's send_timeout), not a bound on the whole answer.
//
// Requests that are cheap to answer need no worker at all. For a GET or HEAD without a body whose
// path the inline filter accepts, the gate runs httplib's request processing itself, on its own
// thread, with a stream that never waits. A handler that finds it would have to wait (generate a
// rock, render) calls its RequestScope's defer_to_worker() and returns; the gate then drops whatever that attempt
// produced and hands the request to a worker, as for every other request. A cached hit so costs
// no thread hand-off, no epoll re-registration and no copy.
#pragma once

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>

namespace rockd {

struct GateConfig {
  std::size_t workers = 32;                        // threads that process complete requests
  std::size_t max_connections = 10000;             // open at once; more are refused with 503
  std::chrono::milliseconds head_timeout{10000};   // from accept (or first byte) to a complete head
  std::chrono::milliseconds read_timeout{10000};   // per read of a request body, once routed
  std::chrono::milliseconds write_timeout{10000};  // a client that takes no byte of its answer for this long is dropped
  std::chrono::milliseconds keep_alive_timeout{5000};
  std::size_t keep_alive_max = 1000;       // requests per connection
  std::size_t max_head_bytes = 48 * 1024;  // request line + headers (httplib: 8 KiB a line)
  // Bytes of unfinished heads the gate holds over all connections (each up to max_head_bytes):
  // past this, the connection whose bytes arrive is answered 503, so 10,000 connections that
  // each send 47 KiB and stop cannot take 470 MB.
  std::size_t max_waiting_bytes = 32u << 20;
  // SO_SNDBUF of accepted sockets; 0 leaves the kernel's autotuning (loopback takes megabytes).
  int send_buffer_bytes = 0;
};

struct GateStats {
  std::size_t open = 0;           // connections now open (waiting in the gate or being served)
  std::size_t waiting = 0;        // of those, parked in the gate (idle, slow or keep-alive)
  std::uint64_t accepted = 0;     // since start
  std::size_t waiting_bytes = 0;  // buffered by the waiting connections (capacity)
  std::uint64_t refused = 0;      // turned away at max_connections or max_waiting_bytes
  std::uint64_t head_timeouts = 0;
  std::uint64_t oversize_heads = 0;
  std::uint64_t malformed_heads = 0;  // refused by the strict parser (400, 405, 501, 505)
  std::size_t writing = 0;            // answers the gate is writing to slow readers now
  std::uint64_t write_timeouts = 0;   // readers dropped for taking nothing for write_timeout
  std::uint64_t served_inline = 0;    // answered on the gate's thread
  std::uint64_t deferred = 0;         // tried there, then handed to a worker
};

// One request as the gate runs it: where it runs, and what its handler asks of the gate. The
// router and the access logger get it as an argument; httplib's own callbacks have a fixed
// signature, so GatedServer carries it across them (the only place that knows how).
class RequestScope {
 public:
  using Clock = std::chrono::steady_clock;
  explicit RequestScope(bool on_gate_thread = false) : on_gate_thread_(on_gate_thread) {}

  // Whether it runs on the gate's thread, where nothing may wait.
  bool on_gate_thread() const { return on_gate_thread_; }
  // On the gate's thread: give this request to a worker instead (the handler returns; its answer
  // and its call of the logger are discarded). On a worker it does nothing.
  void defer_to_worker() {
    if (on_gate_thread_) deferred_ = true;
  }
  bool deferred() const { return deferred_; }
  // The owner of the body the answer is sent from, kept alive (instead of the body copied) while
  // the gate writes what the socket did not take at once.
  void keep_until_sent(std::shared_ptr<const void> owner) { owner_ = std::move(owner); }
  const std::shared_ptr<const void>& owner() const { return owner_; }
  // What to do once the answer has left, or the client stopped taking it; it gets the number of
  // the answer's bytes that were never sent (0 when all were).
  void when_sent(std::function<void(std::uint64_t unsent)> done) { when_sent_ = std::move(done); }
  std::function<void(std::uint64_t)> take_when_sent() { return std::move(when_sent_); }
  // When the router took the request; unset for requests it never saw (httplib's own 400s).
  std::optional<Clock::time_point> routed_at;

 private:
  bool on_gate_thread_;
  bool deferred_ = false;
  std::shared_ptr<const void> owner_;
  std::function<void(std::uint64_t)> when_sent_;
};

class GatedServer : public httplib::Server {
 public:
  explicit GatedServer(GateConfig config = {});
  ~GatedServer() override;
  GatedServer(const GatedServer&) = delete;
  GatedServer& operator=(const GatedServer&) = delete;

  const GateConfig& gate_config() const { return config_; }
  // After bind_to_port: Debian's cpp-httplib listens with a backlog of 5 (CPPHTTPLIB_LISTEN_BACKLOG),
  // so when more clients connect at once the kernel drops their SYNs and they retry a second
  // later (1.1 s p99 latencies under wrk). Listening again on the same socket takes a larger one
  // (capped by net.core.somaxconn).
  void widen_listen_backlog(int backlog = 4096);
  GateStats gate_stats() const;
  // From now on every answer closes its connection, and connections waiting in the gate close.
  void begin_drain();

  // Which requests the gate may try on its own thread (method "GET" or "HEAD", the path without
  // its query); none until this is set. Set before listening.
  void set_inline_filter(std::function<bool(std::string_view method, std::string_view path)> filter);
  // Runs first for every request that passed the gate; true when it answered, else httplib's
  // own routing (Post, Options, …) takes it. Set before listening.
  using Router = std::function<bool(const httplib::Request&, httplib::Response&, RequestScope&)>;
  void set_router(Router router);
  // Runs after every request httplib processed, a deferred attempt included (scope.deferred():
  // its answer was dropped, and the worker that serves it runs the logger again).
  using AccessLogger = std::function<void(const httplib::Request&, const httplib::Response&, RequestScope&)>;
  void set_access_logger(AccessLogger logger);

 private:
  // Called by httplib's accept loop (through an inline task queue) for each accepted socket:
  // parks it in the gate and returns at once.
  bool process_and_close_socket(socket_t sock) override;

  class Gate;
  friend class Gate;
  GateConfig config_;
  std::function<bool(std::string_view, std::string_view)> inline_filter_;
  Router router_;
  AccessLogger logger_;
  std::unique_ptr<Gate> gate_;
};

}  // namespace rockd
