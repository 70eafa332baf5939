// The connection gate: one epoll thread holds every connection that has no complete request
// head (and every answer still being written), a pool of workers runs httplib's request
// processing on those that have one. Every head passes rockd::http::parse_head first.
#include "rockd/gated_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <linux/sockios.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <condition_variable>
#include <cstring>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "rockd/http_head.hpp"
#include "rockd/problem.hpp"

// The internals this file uses (process_request, svr_sock_, process_and_close_socket) are those
// of the 0.11 series; CMakeLists.txt checks the same at configure time.
static_assert(std::string_view(CPPHTTPLIB_VERSION).starts_with("0.11."), "rockd's gate needs cpp-httplib 0.11");

namespace rockd {
namespace {

using Clock = std::chrono::steady_clock;

// How long a connection closed after an answer keeps being read (and the bytes dropped), so that
// closing it with unread data does not reset it before the answer arrives (nginx: lingering_close).
constexpr std::chrono::milliseconds kLinger{2000};
// Deadlines are checked this often; they are coarse on purpose (seconds matter, not milliseconds).
constexpr int kSweepMs = 50;
// Writes up to kSmallWrite wait in the response buffer (at most kCoalesceBytes), so that a head
// leaves together with its body.
constexpr std::size_t kSmallWrite = 4096, kCoalesceBytes = 64 * 1024;
// What an empty std::string holds without allocating (15 in libstdc++).
const std::size_t kInlineCapacity = std::string().capacity();
// Requests answered inline per readiness event of one connection (pipelined ones), so that one
// client cannot keep the gate from the others.
constexpr int kInlineRounds = 8;

// The request this thread is processing, for the router and logger that httplib calls with its
// fixed signature; set around each process_request call and nowhere else.
thread_local RequestScope* t_scope = nullptr;

// Sets t_scope for one process_request call.
class ScopeGuard {
 public:
  explicit ScopeGuard(RequestScope& scope) { t_scope = &scope; }
  ~ScopeGuard() { t_scope = nullptr; }
  ScopeGuard(const ScopeGuard&) = delete;
  ScopeGuard& operator=(const ScopeGuard&) = delete;
};

// A complete answer written by the gate itself, for requests that never reach a worker. Every
// one of them closes its connection.
std::string canned_answer(int status, const std::string& detail, bool retry) {
  const std::string body = problem_json(status, detail);
  std::string out = "HTTP/1.1 " + std::to_string(status) + " " + problem_title(status) + "\r\n";
  // The same CORS header as every rockd answer, so that a gallery in another origin can read it.
  out +=
      "Content-Type: application/problem+json\r\nCache-Control: no-store\r\nConnection: close\r\n"
      "Access-Control-Allow-Origin: *\r\n";
  if (retry) out += "Retry-After: 1\r\n";
  if (status == 405) out += "Allow: GET, HEAD, OPTIONS\r\n";
  out += "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  return out;
}

// Bytes the kernel still holds unsent or unacknowledged for this socket.
std::size_t queued_bytes(int fd) {
  int queued = 0;
  return ioctl(fd, SIOCOUTQ, &queued) == 0 && queued > 0 ? static_cast<std::size_t>(queued) : 0;
}

// Waits until `fd` is ready for `events` or `timeout` passes; false on timeout or error.
bool wait_for(int fd, short events, std::chrono::milliseconds timeout) {
  pollfd p{fd, events, 0};
  int r;
  do r = poll(&p, 1, static_cast<int>(timeout.count()));
  while (r < 0 && errno == EINTR);
  return r > 0 && (p.revents & (events | POLLHUP | POLLERR)) != 0 && (p.revents & POLLNVAL) == 0;
}

// Waits for room to write; false once the client has taken no byte for `timeout`. The kernel
// reports room only when half its (megabytes of) send buffer is free, which a slow reader may
// take minutes to drain: progress is the queue shrinking, as nginx's send_timeout counts it.
bool wait_writable(int fd, std::chrono::milliseconds timeout) {
  const auto slice = std::min(timeout, std::chrono::milliseconds(250));
  const auto start = Clock::now();
  std::size_t queued = queued_bytes(fd);
  while (!wait_for(fd, POLLOUT, slice)) {
    const std::size_t now_queued = queued_bytes(fd);
    // Room for at least what left: write it instead of waiting for the half-empty mark.
    if (now_queued < queued) return true;
    queued = now_queued;
    if (Clock::now() - start >= timeout) return false;
  }
  return true;
}

// Sends what the socket takes now, without waiting; the bytes sent, or -1 when the connection broke.
ssize_t send_now(int fd, iovec* iov, int count) {
  msghdr msg{};
  msg.msg_iov = iov;
  msg.msg_iovlen = static_cast<std::size_t>(count);
  ssize_t n;
  do n = sendmsg(fd, &msg, MSG_NOSIGNAL | MSG_DONTWAIT);
  while (n < 0 && errno == EINTR);
  if (n < 0) return errno == EAGAIN || errno == EWOULDBLOCK ? 0 : -1;
  return n;
}

// Drops `n` sent bytes from the front of the iovecs.
void advance(iovec*& iov, int& count, std::size_t n) {
  while (count > 0 && n >= iov->iov_len) {
    n -= iov->iov_len;
    ++iov;
    --count;
  }
  if (count > 0) {
    iov->iov_base = static_cast<char*>(iov->iov_base) + n;
    iov->iov_len -= n;
  }
}

// Writes every byte of the iovecs; false once the client has taken nothing for `timeout`.
bool send_all(int fd, iovec* iov, int count, std::chrono::milliseconds timeout) {
  while (count > 0) {
    const ssize_t n = send_now(fd, iov, count);
    if (n < 0) return false;
    if (n == 0 && !wait_writable(fd, timeout)) return false;
    advance(iov, count, static_cast<std::size_t>(n));
  }
  return true;
}

void address_of(int fd, bool peer, std::string& ip, int& port) {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  if ((peer ? getpeername(fd, reinterpret_cast<sockaddr*>(&addr), &len)
            : getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len)) != 0)
    return;
  char text[INET6_ADDRSTRLEN] = {};
  if (addr.ss_family == AF_INET) {
    const auto* a = reinterpret_cast<const sockaddr_in*>(&addr);
    inet_ntop(AF_INET, &a->sin_addr, text, sizeof text);
    port = ntohs(a->sin_port);
  } else if (addr.ss_family == AF_INET6) {
    const auto* a = reinterpret_cast<const sockaddr_in6*>(&addr);
    inet_ntop(AF_INET6, &a->sin6_addr, text, sizeof text);
    port = ntohs(a->sin6_port);
  }
  ip = text;
}

// httplib's accept loop hands each socket to a task queue; this one runs the task at once, on the
// accept thread, because the task (parking the socket in the gate) never blocks.
class InlineQueue final : public httplib::TaskQueue {
 public:
  void enqueue(std::function<void()> fn) override { fn(); }
  void shutdown() override {}
};

// One client connection: the bytes it has sent that no request has consumed yet, the request
// being served, and the tail of an answer still being written.
struct Connection {
  explicit Connection(int socket) : fd(socket) {}
  ~Connection() {
    if (when_sent) when_sent(unsent_bytes());  // the client went away before taking the rest
    if (fd >= 0) close(fd);
  }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  int fd;
  std::string in;  // received bytes; [pos, size) not consumed yet
  std::size_t pos = 0;
  std::size_t scanned = 0;  // head end searched (and early checks made) up to here, relative to pos
  Clock::time_point deadline;
  bool idle = false;         // a keep-alive connection that has sent nothing since its last answer
  bool peer_done = false;    // the client shut down its side (after a complete request, still answered)
  bool lingering = false;    // answered and closing: reading until the client closes, dropping the bytes
  bool linger_next = false;  // from a worker: the gate is to linger-close it
  std::size_t served = 0;
  std::size_t counted = 0;  // heap bytes of `in` that the gate counts for it while parked

  // The request at pos, once its head has passed parse_head and been rewritten canonically:
  // [pos, request_end) is what httplib reads.
  std::size_t request_end = 0;
  bool keep_alive = true;  // after this request's answer
  bool inline_ok = false;  // a GET or HEAD without a body on a path the inline filter takes

  // The tail of an answer the socket did not take at once: copied bytes (the head), then a view
  // of the body that `unsent_owner` keeps alive, so that a slow reader of a cached rock holds a
  // reference, not a copy. The gate writes it as the client reads (`writing`), then closes the
  // connection if close_after_unsent, and calls `when_sent` with the bytes it could not send.
  std::string unsent;
  std::string_view unsent_body;
  std::shared_ptr<const void> unsent_owner;
  bool close_after_unsent = false;
  bool writing = false;
  std::size_t queued_at_last_write = 0;
  std::function<void(std::uint64_t)> when_sent;
  bool has_unsent() const { return !unsent.empty() || !unsent_body.empty(); }
  std::uint64_t unsent_bytes() const { return unsent.size() + unsent_body.size(); }
  void drop_unsent() {
    std::string().swap(unsent);
    unsent_body = {};
    unsent_owner.reset();
  }
  void report_sent() {
    if (auto done = std::move(when_sent)) {
      when_sent = nullptr;
      done(unsent_bytes());
    }
  }
  std::string remote_ip, local_ip;
  int remote_port = 0, local_port = 0;

  std::size_t buffered() const { return in.size() - pos; }
  std::string_view rest() const { return {in.data() + pos, in.size() - pos}; }
  void compact() {
    in.erase(0, pos);
    request_end -= std::min(request_end, pos);
    pos = 0;
    scanned = 0;
  }
};

// httplib's view of a connection while its request is processed: reads come from the canonical
// head and end with it (rockd reads no body, and no byte after the head is ever httplib's), writes
// gather in a response buffer and leave in as few sends as possible. On the gate's thread
// (`on_gate`) it never waits: what the socket does not take at once goes to the connection's
// `unsent`. On a worker it waits for small writes; a large body whose owner is known goes the
// same way as on the gate, and the gate writes the rest as the client reads it.
class GateStream final : public httplib::Stream {
 public:
  GateStream(Connection& c, const GateConfig& config, const RequestScope& scope)
      : c_(c), config_(config), scope_(scope), on_gate_(scope.on_gate_thread()) {}

  bool is_readable() const override { return c_.pos < c_.request_end; }
  bool is_writable() const override { return !broken_; }

  ssize_t read(char* ptr, size_t size) override {
    if (c_.pos >= c_.request_end) return -1;
    const std::size_t n = std::min(size, c_.request_end - c_.pos);
    std::memcpy(ptr, c_.in.data() + c_.pos, n);
    c_.pos += n;
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (scope_.deferred()) return static_cast<ssize_t>(size);  // a worker answers this request
    if (broken_) {
      dropped_ += size;
      return -1;
    }
    // Small writes (the head, chunk framing) gather; a body goes out from its own buffer, after
    // whatever gathered, in the same sendmsg: no copy of the body, one call for head and body.
    if (size <= kSmallWrite && out_.size() + size <= kCoalesceBytes && !c_.has_unsent()) {
      out_.append(ptr, size);
      return static_cast<ssize_t>(size);
    }
    iovec iov[2] = {{out_.data(), out_.size()}, {const_cast<char*>(ptr), size}};
    const bool keep = on_gate_ || (size > kSmallWrite && scope_.owner()) || c_.has_unsent();
    const bool ok = keep ? send_or_keep(iov, 2) : send_all(c_.fd, iov, 2, config_.write_timeout);
    if (!ok) {
      broken_ = true;
      dropped_ += out_.size() + size;
    }
    out_.clear();
    return ok ? static_cast<ssize_t>(size) : -1;
  }

  // Sends what is still buffered; false when the client stopped taking bytes.
  bool flush() {
    if (!out_.empty() && !broken_ && !scope_.deferred()) {
      iovec iov{out_.data(), out_.size()};
      const bool keep = on_gate_ || c_.has_unsent();
      if (!(keep ? send_or_keep(&iov, 1) : send_all(c_.fd, &iov, 1, config_.write_timeout))) {
        broken_ = true;
        dropped_ += out_.size();
      }
      out_.clear();
    }
    return !broken_;
  }
  // Bytes of the answer that never reached the socket because the client stopped taking them.
  std::uint64_t dropped() const { return dropped_; }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = c_.remote_ip;
    port = c_.remote_port;
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip = c_.local_ip;
    port = c_.local_port;
  }
  socket_t socket() const override { return c_.fd; }

 private:
  // Sends what the socket takes now and keeps the rest, in order, for the gate. The body (the
  // last, large part) is kept by reference when its owner is known, else copied.
  bool send_or_keep(iovec* iov, int count) {
    std::size_t sent = 0;
    if (!c_.has_unsent()) {
      const ssize_t n = send_now(c_.fd, iov, count);
      if (n < 0) return false;
      sent = static_cast<std::size_t>(n);
    }
    if (!c_.unsent_body.empty()) {  // something follows the body: keep it all as bytes
      c_.unsent.append(c_.unsent_body);
      c_.unsent_body = {};
      c_.unsent_owner.reset();
    }
    for (int i = 0; i < count; ++i) {
      const std::size_t skip = std::min(sent, iov[i].iov_len);
      const std::string_view rest(static_cast<const char*>(iov[i].iov_base) + skip, iov[i].iov_len - skip);
      sent -= skip;
      if (rest.empty()) continue;
      if (i == count - 1 && iov[i].iov_len > kSmallWrite && scope_.owner()) {
        c_.unsent_body = rest;
        c_.unsent_owner = scope_.owner();
      } else {
        c_.unsent.append(rest);
      }
    }
    return true;
  }

  Connection& c_;
  const GateConfig& config_;
  const RequestScope& scope_;
  const bool on_gate_;
  std::string out_;
  bool broken_ = false;
  std::uint64_t dropped_ = 0;
};

}  // namespace

class GatedServer::Gate {
 public:
  Gate(GatedServer& server, const GateConfig& config) : server_(server), config_(config) {
    limits_.max_head = config_.max_head_bytes;
    epoll_ = epoll_create1(EPOLL_CLOEXEC);
    wake_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.ptr = nullptr;  // the wake-up descriptor
    epoll_ctl(epoll_, EPOLL_CTL_ADD, wake_, &ev);
    gate_thread_ = std::thread([this] { run_gate(); });
    for (std::size_t i = 0; i < std::max<std::size_t>(1, config_.workers); ++i)
      workers_.emplace_back([this] { run_worker(); });
  }

  ~Gate() {
    stopping_ = true;
    wake();
    {
      std::lock_guard lock(work_mutex_);
      work_ready_.notify_all();
    }
    gate_thread_.join();
    for (auto& w : workers_) w.join();
    close(wake_);
    close(epoll_);
    // Whatever is still queued or parked closes with its Connection.
  }

  // From the accept thread.
  void admit(int fd) {
    ++accepted_;
    fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
    auto c = std::make_unique<Connection>(fd);
    if (open_.load() >= config_.max_connections || draining_) {
      ++refused_;
      // Answered and lingered like every refusal, so that the client reads the 503 instead of a
      // reset; a lingering connection holds a descriptor for at most kLinger.
      c->linger_next = true;
      c->unsent = canned_answer(
          503,
          draining_ ? "rockd is shutting down"
                    : "too many open connections (at most " + std::to_string(config_.max_connections) + ")",
          true);
      ++open_;
      return hand_to_gate(std::move(c));
    }
    ++open_;
    const int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    if (config_.send_buffer_bytes > 0)
      setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &config_.send_buffer_bytes, sizeof config_.send_buffer_bytes);
    address_of(fd, true, c->remote_ip, c->remote_port);
    address_of(fd, false, c->local_ip, c->local_port);
    c->deadline = Clock::now() + config_.head_timeout;
    hand_to_gate(std::move(c));
  }

  void begin_drain() {
    draining_ = true;
    wake();
  }

  GateStats stats() const {
    GateStats s;
    s.open = open_.load();
    s.waiting = waiting_.load();
    s.waiting_bytes = waiting_bytes_.load();
    s.accepted = accepted_.load();
    s.refused = refused_.load();
    s.head_timeouts = head_timeouts_.load();
    s.oversize_heads = oversize_.load();
    s.malformed_heads = malformed_.load();
    s.served_inline = served_inline_.load();
    s.deferred = deferred_.load();
    s.writing = writing_.load();
    s.write_timeouts = write_timeouts_.load();
    return s;
  }

 private:
  void wake() {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_, &one, sizeof one);
  }

  void hand_to_gate(std::unique_ptr<Connection> c) {
    {
      std::lock_guard lock(handoff_mutex_);
      handoff_.push_back(std::move(c));
    }
    wake();
  }

  void finish(std::unique_ptr<Connection> c) {
    c.reset();
    --open_;
  }

  // ---- the gate thread: owns every parked connection ----

  void run_gate() {
    std::vector<epoll_event> events(512);
    auto next_sweep = Clock::now();
    while (!stopping_) {
      const int n = epoll_wait(epoll_, events.data(), static_cast<int>(events.size()), kSweepMs);
      for (int i = 0; i < n; ++i) {
        auto* c = static_cast<Connection*>(events[i].data.ptr);
        if (c == nullptr) {
          std::uint64_t count;
          [[maybe_unused]] const ssize_t r = ::read(wake_, &count, sizeof count);
          take_handoff();
        } else if (parked_.count(c)) {
          if (c->writing)
            write_some(c);
          else
            on_readable(c);
        }
      }
      if (const auto now = Clock::now(); now >= next_sweep) {
        sweep(now);
        next_sweep = now + std::chrono::milliseconds(kSweepMs);
      }
    }
    for (auto& [c, owned] : parked_) finish(std::move(owned));
    parked_.clear();
    waiting_ = 0;
  }

  void take_handoff() {
    std::vector<std::unique_ptr<Connection>> batch;
    {
      std::lock_guard lock(handoff_mutex_);
      batch.swap(handoff_);
    }
    for (auto& owned : batch) {
      if (draining_ && owned->idle && !owned->has_unsent()) {
        finish(std::move(owned));
        continue;
      }
      Connection* c = owned.get();
      if (!park(std::move(owned))) continue;
      if (c->has_unsent()) {
        begin_writing(c);
      } else if (c->linger_next) {
        begin_linger(c);
      } else if (c->buffered() > 0) {
        read_and_decide(c);  // a pipelined request, maybe already whole (and what the kernel holds)
      }
    }
    publish();
    if (!draining_) return;
    // Idle keep-alive connections close; the others may still send their request.
    std::vector<Connection*> idle;
    for (const auto& [c, owned] : parked_)
      if (c->idle && !c->lingering && !c->writing) idle.push_back(c);
    for (Connection* c : idle) finish(take_parked(c));
    publish();
  }

  // Registers a connection with epoll: for reading, or for writing while it has an answer to send.
  bool park(std::unique_ptr<Connection> c) {
    epoll_event ev{};
    // Edge-triggered: an event per arrival of new bytes (or of room), each used until EAGAIN.
    ev.events = EPOLLIN | EPOLLRDHUP | EPOLLET;
    ev.data.ptr = c.get();
    if (epoll_ctl(epoll_, EPOLL_CTL_ADD, c->fd, &ev) != 0) {
      finish(std::move(c));
      return false;
    }
    Connection* raw = c.get();
    parked_.emplace(raw, std::move(c));
    recount(raw);
    return true;
  }

  void watch(Connection* c, std::uint32_t events) {
    epoll_event ev{};
    ev.events = events | EPOLLRDHUP | EPOLLET;
    ev.data.ptr = c;
    epoll_ctl(epoll_, EPOLL_CTL_MOD, c->fd, &ev);
  }

  // Brings the count of a parked connection's buffer up to date. Only heap memory counts: an
  // empty string's inline capacity is part of the Connection.
  void recount(Connection* c) {
    const std::size_t heap = c->in.capacity() > kInlineCapacity ? c->in.capacity() : 0;
    parked_bytes_ = parked_bytes_ - c->counted + heap;
    c->counted = heap;
  }

  void publish() {
    waiting_ = parked_.size();
    waiting_bytes_ = parked_bytes_;
  }

  std::unique_ptr<Connection> take_parked(Connection* c) {
    epoll_ctl(epoll_, EPOLL_CTL_DEL, c->fd, nullptr);
    if (c->writing) --writing_;
    c->writing = false;
    auto it = parked_.find(c);
    auto owned = std::move(it->second);
    parked_.erase(it);
    parked_bytes_ -= owned->counted;
    owned->counted = 0;
    publish();
    return owned;
  }

  // The figures are published once the connection's fate is decided, so that a reader of the
  // stats never sees the moment between a buffer's growth and its refusal.
  void on_readable(Connection* c) {
    read_and_decide(c);
    publish();
  }

  void read_and_decide(Connection* c) {
    for (;;) {
      char buf[16384];
      bool eof = false, drained = true;
      for (;;) {
        const ssize_t n = recv(c->fd, buf, sizeof buf, MSG_DONTWAIT);
        if (n > 0) {
          if (!c->lingering) c->in.append(buf, static_cast<std::size_t>(n));
          // Enough for a decision; the rest stays in the kernel until these bytes are used.
          if (c->buffered() > config_.max_head_bytes) {
            drained = false;
            break;
          }
          continue;
        }
        if (n == 0)
          eof = true;
        else if (errno == EINTR)
          continue;
        else if (errno != EAGAIN && errno != EWOULDBLOCK)
          eof = true;
        break;
      }
      recount(c);
      if (c->lingering) {
        if (eof) finish(take_parked(c));
        return;
      }
      c->peer_done = c->peer_done || eof;
      // Edge-triggered: bytes left in the kernel raise no new event, so they are read now, once
      // the buffered ones are used, instead of waiting for bytes that may never come.
      if (!decide(c) || drained) return;
    }
  }

  // What the bytes a parked connection has sent call for: nothing yet, a refusal, or its request
  // (on this thread if it is cheap, else on a worker). Every head passes parse_head here, and
  // httplib only ever reads the canonical head it makes.
  // True while it waits, parked, for more bytes of a head.
  bool decide(Connection* c) {
    for (int round = 0;; ++round) {
      // Empty lines before a request line are ignored (RFC 9112 §2.2).
      if (const std::size_t skip = http::leading_empty_lines(c->rest()); skip > 0) {
        c->pos += skip;
        c->scanned = 0;
      }
      if (c->buffered() > 0 && c->idle) {  // a keep-alive connection starts its next request
        c->idle = false;
        c->deadline = Clock::now() + config_.head_timeout;
      }
      const std::string_view bytes = c->rest();
      if (auto refusal = http::refuse_early(bytes, c->scanned)) return refuse(c, *refusal), false;
      const std::size_t end = http::head_end(bytes, c->scanned);
      if (end == std::string_view::npos) {
        c->scanned = bytes.size();
        if (const auto r = http::refuse_unfinished(bytes, limits_)) {
          ++oversize_;
          refuse(c, *r);
          return false;
        }
        if (c->peer_done) return finish(take_parked(c)), false;  // gone before finishing its request
        if (parked_bytes_ > config_.max_waiting_bytes) {
          ++refused_;
          refuse(c, {503, "rockd holds too many unfinished request heads; retry"}, true);
          return false;
        }
        if (c->buffered() == 0 && !c->idle && c->served > 0) {  // nothing left after the last request
          c->idle = true;
          c->deadline = Clock::now() + config_.keep_alive_timeout;
          std::string().swap(c->in);
          c->pos = c->scanned = 0;
          recount(c);
        }
        return true;
      }
      auto parsed = http::parse_head(bytes.substr(0, end), limits_);
      if (auto* r = std::get_if<http::Refusal>(&parsed)) {
        if (r->status == 431) ++oversize_;
        refuse(c, *r);
        return false;
      }
      http::Head& head = std::get<http::Head>(parsed);
      // The canonical head takes the raw one's place. A body that was announced is never read:
      // it and whatever follows are dropped, and the connection closes after the answer.
      if (head.has_body) c->in.resize(c->pos + end);
      c->in.replace(c->pos, end, head.canonical);
      c->request_end = c->pos + head.canonical.size();
      c->scanned = 0;
      c->keep_alive = head.keep_alive && !c->peer_done;
      const std::string_view path = std::string_view(head.target).substr(0, head.target.find('?'));
      c->inline_ok = (head.method == "GET" || head.method == "HEAD") && !head.has_body && server_.inline_filter_ &&
                     server_.inline_filter_(head.method, path);
      recount(c);
      if (!c->inline_ok || round >= kInlineRounds) return dispatch(take_parked(c)), false;
      if (!serve_inline(c)) return false;  // deferred to a worker, closed, or writing its answer
    }
  }

  // Answers the request at a parked connection's head on this thread. True when the connection
  // is still parked, reading, and may hold the next request.
  bool serve_inline(Connection* c) {
    const std::size_t start = c->pos;
    const bool last = draining_ || stopping_ || c->served + 1 >= config_.keep_alive_max || !c->keep_alive;
    bool closed = false, ok, sent, deferred;
    {
      RequestScope scope(true);
      const ScopeGuard guard(scope);
      GateStream stream(*c, config_, scope);
      ok = server_.process_request(stream, last, closed, nullptr);
      sent = stream.flush();
      deferred = scope.deferred();
      if (!deferred) c->when_sent = scope.take_when_sent();
    }
    if (deferred) {
      ++deferred_;
      c->pos = start;  // the request, untouched, for a worker
      c->drop_unsent();
      dispatch(take_parked(c));
      return false;
    }
    ++served_inline_;
    ++c->served;
    c->pos = c->request_end;
    c->compact();
    const bool done = !ok || !sent || closed || last;
    if (c->has_unsent()) {  // the socket is full: the gate writes the rest as the client reads
      c->close_after_unsent = done;
      begin_writing(c);
      return false;
    }
    c->report_sent();
    if (done) {
      close_after_answer(c);
      return false;
    }
    c->deadline = Clock::now() + config_.head_timeout;
    return true;
  }

  // After the answer that ends a connection: closed at once when the client sent nothing more,
  // else lingering, so that its unread bytes do not reset the answer away.
  void close_after_answer(Connection* c) {
    if (c->buffered() == 0 && c->peer_done) return finish(take_parked(c));
    begin_linger(c);
  }

  // Writes a gate answer (408, 4xx for a head that failed, 503) and lingers.
  void refuse(Connection* c, const http::Refusal& r, bool retry = false) {
    if (r.status != 503 && r.status != 408 && r.status != 431 && r.status != 414) ++malformed_;
    const std::string answer = canned_answer(r.status, r.detail, retry);
    [[maybe_unused]] const ssize_t n = send(c->fd, answer.data(), answer.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    begin_linger(c);
    publish();
  }

  // Closes the sending side and keeps reading until the client closes too or the linger time
  // passes; nothing it sends is looked at.
  void begin_linger(Connection* c) {
    shutdown(c->fd, SHUT_WR);
    c->lingering = true;
    c->linger_next = false;
    std::string().swap(c->in);  // its memory goes back now, not when the linger ends
    c->pos = c->scanned = c->request_end = 0;
    recount(c);
    c->deadline = Clock::now() + kLinger;
    read_and_decide(c);  // what already arrived, and the client's close if it came
  }

  // ---- answers written by the gate as the client reads them ----

  void begin_writing(Connection* c) {
    c->writing = true;
    ++writing_;
    c->deadline = Clock::now() + config_.write_timeout;
    c->queued_at_last_write = queued_bytes(c->fd);
    watch(c, EPOLLOUT);
    write_some(c);
  }

  void write_some(Connection* c) {
    while (c->has_unsent()) {
      iovec iov[2] = {{c->unsent.data(), c->unsent.size()},
                      {const_cast<char*>(c->unsent_body.data()), c->unsent_body.size()}};
      const ssize_t n = send_now(c->fd, iov, 2);
      if (n < 0) return finish(take_parked(c));  // the client went away: when_sent says how much it missed
      if (n == 0) return;                        // full: the next EPOLLOUT (or the sweep) goes on
      auto sent = static_cast<std::size_t>(n);
      const std::size_t head = std::min(sent, c->unsent.size());
      c->unsent.erase(0, head);
      c->unsent_body.remove_prefix(sent - head);
      c->deadline = Clock::now() + config_.write_timeout;
      c->queued_at_last_write = queued_bytes(c->fd);
    }
    c->drop_unsent();
    c->report_sent();
    c->writing = false;
    --writing_;
    watch(c, EPOLLIN);
    if (c->linger_next) return begin_linger(c);
    if (c->close_after_unsent || stopping_) return close_after_answer(c);
    c->deadline = Clock::now() + config_.head_timeout;
    read_and_decide(c);  // a pipelined request may be waiting (edge-triggered: read it now)
  }

  void sweep(Clock::time_point now) {
    std::vector<Connection*> expired;
    for (const auto& [c, owned] : parked_)
      if (now >= c->deadline) expired.push_back(c);
    for (Connection* c : expired) {
      if (c->writing) {
        // The kernel signals room only when half its send buffer is free; a slow reader that
        // still takes bytes is progress, and gets more time (and whatever fits now).
        if (const std::size_t queued = queued_bytes(c->fd); queued < c->queued_at_last_write) {
          c->queued_at_last_write = queued;
          c->deadline = now + config_.write_timeout;
          if (parked_.count(c)) write_some(c);
          continue;
        }
        ++write_timeouts_;
        finish(take_parked(c));
      } else if (c->lingering || c->idle || c->buffered() == 0) {
        finish(take_parked(c));  // nothing asked, nothing to answer
      } else {
        ++head_timeouts_;
        refuse(c, {408, "the request head did not arrive in time"});
      }
    }
    // A slow reader's queue shrinks between deadlines too: top it up without waiting for the
    // kernel's half-empty mark, so that the client's pace, not that mark, sets the throughput.
    if (writing_ > 0) {
      std::vector<Connection*> writers;
      for (const auto& [c, owned] : parked_)
        if (c->writing && queued_bytes(c->fd) < c->queued_at_last_write) writers.push_back(c);
      for (Connection* c : writers)
        if (parked_.count(c)) write_some(c);
    }
    publish();
  }

  // ---- workers: serve one request each time a connection is handed to them ----

  void dispatch(std::unique_ptr<Connection> c) {
    {
      std::lock_guard lock(work_mutex_);
      work_.push_back(std::move(c));
    }
    work_ready_.notify_one();
  }

  void run_worker() {
    for (;;) {
      std::unique_ptr<Connection> c;
      {
        std::unique_lock lock(work_mutex_);
        work_ready_.wait(lock, [this] { return stopping_ || !work_.empty(); });
        if (work_.empty()) return;  // stopping
        c = std::move(work_.front());
        work_.pop_front();
      }
      serve(std::move(c));
    }
  }

  void serve(std::unique_ptr<Connection> c) {
    const bool last = draining_ || stopping_ || c->served + 1 >= config_.keep_alive_max || !c->keep_alive;
    bool closed = false, ok, sent;
    std::uint64_t dropped;
    {
      RequestScope scope;
      const ScopeGuard guard(scope);
      GateStream stream(*c, config_, scope);
      ok = server_.process_request(stream, last, closed, nullptr);
      sent = stream.flush();
      dropped = stream.dropped();
      c->when_sent = scope.take_when_sent();
    }
    ++c->served;
    c->pos = c->request_end;
    c->compact();
    const bool done = !ok || !sent || closed || last || stopping_;
    if (c->has_unsent() && sent) {  // a large body: the gate writes it as the client reads
      c->close_after_unsent = done;
      return hand_to_gate(std::move(c));
    }
    if (c->when_sent) {
      auto report = std::move(c->when_sent);
      c->when_sent = nullptr;
      report(dropped);
    }
    c->drop_unsent();
    if (done) {
      if (!sent || (c->buffered() == 0 && c->peer_done)) return finish(std::move(c));
      c->linger_next = true;
      return hand_to_gate(std::move(c));
    }
    keep_alive(std::move(c));
  }

  // After an answer on a connection that stays open: back to the gate, to wait for (or read the
  // rest of) its next request.
  void keep_alive(std::unique_ptr<Connection> c) {
    if (c->peer_done && c->buffered() == 0) return finish(std::move(c));
    c->idle = c->buffered() == 0;
    if (c->idle) {
      std::string().swap(c->in);  // an idle connection waits with no buffer at all
      c->pos = c->scanned = c->request_end = 0;
    }
    c->deadline = Clock::now() + (c->idle ? config_.keep_alive_timeout : config_.head_timeout);
    hand_to_gate(std::move(c));
  }

  GatedServer& server_;
  const GateConfig& config_;
  http::Limits limits_;
  int epoll_ = -1, wake_ = -1;
  std::atomic<bool> stopping_{false}, draining_{false};
  std::atomic<std::size_t> open_{0}, waiting_{0}, writing_{0};
  std::atomic<std::uint64_t> accepted_{0}, refused_{0}, head_timeouts_{0}, oversize_{0}, malformed_{0},
      served_inline_{0}, deferred_{0}, write_timeouts_{0};

  std::unordered_map<Connection*, std::unique_ptr<Connection>> parked_;  // gate thread only
  std::size_t parked_bytes_ = 0;               // gate thread only: capacity of the parked connections' buffers
  std::atomic<std::size_t> waiting_bytes_{0};  // the same, for stats
  std::mutex handoff_mutex_;
  std::vector<std::unique_ptr<Connection>> handoff_;  // to the gate: new and kept-alive connections

  std::mutex work_mutex_;
  std::condition_variable work_ready_;
  std::deque<std::unique_ptr<Connection>> work_;  // to the workers: complete heads

  std::thread gate_thread_;
  std::vector<std::thread> workers_;
};

GatedServer::GatedServer(GateConfig config) : config_(config) {
  new_task_queue = [] { return new InlineQueue; };
  // The gate keeps these itself; httplib only writes them into the Keep-Alive header.
  set_keep_alive_max_count(config_.keep_alive_max);
  set_keep_alive_timeout(std::chrono::duration_cast<std::chrono::seconds>(config_.keep_alive_timeout).count());
  set_read_timeout(std::chrono::duration_cast<std::chrono::seconds>(config_.read_timeout).count(), 0);
  set_write_timeout(std::chrono::duration_cast<std::chrono::seconds>(config_.write_timeout).count(), 0);
  set_payload_max_length(64 * 1024);  // no body is ever read (the gate's stream ends with the head)
  // rockd honours no Range (http_head.hpp drops it): HEAD answers must not claim otherwise.
  set_post_routing_handler([](const httplib::Request&, httplib::Response& res) { res.headers.erase("Accept-Ranges"); });
  gate_ = std::make_unique<Gate>(*this, config_);
}

GatedServer::~GatedServer() { gate_.reset(); }

void GatedServer::widen_listen_backlog(int backlog) {
  if (const socket_t fd = svr_sock_; fd != INVALID_SOCKET) ::listen(fd, backlog);
}

GateStats GatedServer::gate_stats() const { return gate_->stats(); }

void GatedServer::begin_drain() { gate_->begin_drain(); }

void GatedServer::set_inline_filter(std::function<bool(std::string_view, std::string_view)> filter) {
  inline_filter_ = std::move(filter);
}

// httplib calls these two on the thread that runs process_request, where t_scope is set.
void GatedServer::set_router(Router router) {
  router_ = std::move(router);
  set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    RequestScope& scope = *t_scope;
    scope.routed_at = RequestScope::Clock::now();
    return router_(req, res, scope) ? HandlerResponse::Handled : HandlerResponse::Unhandled;
  });
}

void GatedServer::set_access_logger(AccessLogger logger) {
  logger_ = std::move(logger);
  set_logger([this](const httplib::Request& req, const httplib::Response& res) { logger_(req, res, *t_scope); });
}

bool GatedServer::process_and_close_socket(socket_t sock) {
  gate_->admit(sock);
  return true;
}

}  // namespace rockd
