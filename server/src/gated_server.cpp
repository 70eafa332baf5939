// The connection gate: one epoll thread holds every connection that has no complete request
// head, a pool of workers runs httplib's request processing on those that have one.
#include "rockd/gated_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cctype>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include "rockd/problem.hpp"

namespace rockd {
namespace {

using Clock = std::chrono::steady_clock;

// How long a connection closed by the gate after an error answer keeps being read (and the bytes
// dropped), so that closing it with unread data does not reset it before the answer arrives.
constexpr std::chrono::milliseconds kLinger{2000};
// Deadlines are checked this often; they are coarse on purpose (seconds matter, not milliseconds).
constexpr int kSweepMs = 50;
// Writes up to kSmallWrite wait in the response buffer (at most kCoalesceBytes), so that a head
// leaves together with its body.
constexpr std::size_t kSmallWrite = 4096, kCoalesceBytes = 64 * 1024;
// httplib's longest header line (CPPHTTPLIB_HEADER_MAX_LENGTH, with its CRLF).
constexpr std::size_t kHeaderLineBytes = 8192;
// What an empty std::string holds without allocating (15 in libstdc++).
const std::size_t kInlineCapacity = std::string().capacity();
// Requests answered inline per readiness event of one connection (pipelined ones), so that one
// client cannot keep the gate from the others.
constexpr int kInlineRounds = 8;

// The inline attempt running on this thread; only the gate's thread ever has one.
struct InlineAttempt {
  bool active = false;
  bool deferred = false;
  std::shared_ptr<const void> owner;  // keeps the body being sent alive (keep_until_sent)
};
thread_local InlineAttempt t_inline;

// A complete answer written by the gate itself, for requests that never reach a worker.
std::string canned_answer(int status, const std::string& detail, bool retry) {
  const std::string body = problem_json(status, detail);
  std::string out = "HTTP/1.1 " + std::to_string(status) + " " + problem_title(status) + "\r\n";
  // The same CORS header as every rockd answer, so that a gallery in another origin can read it.
  out +=
      "Content-Type: application/problem+json\r\nCache-Control: no-store\r\nConnection: close\r\n"
      "Access-Control-Allow-Origin: *\r\n";
  if (retry) out += "Retry-After: 1\r\n";
  out += "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  return out;
}

// Waits until `fd` is ready for `events` or `timeout` passes; false on timeout or error.
bool wait_for(int fd, short events, std::chrono::milliseconds timeout) {
  pollfd p{fd, events, 0};
  int r;
  do r = poll(&p, 1, static_cast<int>(timeout.count()));
  while (r < 0 && errno == EINTR);
  return r > 0 && (p.revents & (events | POLLHUP | POLLERR)) != 0 && (p.revents & POLLNVAL) == 0;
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

// Writes every byte of the iovecs, waiting for room up to `timeout` each time the socket is full.
bool send_all(int fd, iovec* iov, int count, std::chrono::milliseconds timeout) {
  while (count > 0) {
    msghdr msg{};
    msg.msg_iov = iov;
    msg.msg_iovlen = static_cast<std::size_t>(count);
    const ssize_t n = sendmsg(fd, &msg, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      if ((errno == EAGAIN || errno == EWOULDBLOCK) && wait_for(fd, POLLOUT, timeout)) continue;
      return false;
    }
    auto left = static_cast<std::size_t>(n);
    while (count > 0 && left >= iov->iov_len) {
      left -= iov->iov_len;
      ++iov;
      --count;
    }
    if (count > 0) {
      iov->iov_base = static_cast<char*>(iov->iov_base) + left;
      iov->iov_len -= left;
    }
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

// One client connection and the bytes it has sent that httplib has not consumed yet.
struct Connection {
  explicit Connection(int socket) : fd(socket) {}
  ~Connection() {
    if (fd >= 0) close(fd);
  }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  int fd;
  std::string in;  // received bytes; [pos, size) not consumed yet
  std::size_t pos = 0;
  std::size_t scanned = 0;  // head end searched up to here (relative to pos)
  Clock::time_point deadline;
  bool idle = false;       // a keep-alive connection that has sent nothing since its last answer
  bool peer_done = false;  // the client shut down its side (after a complete request, still answered)
  bool lingering = false;  // answered by the gate; reading until the client closes, then closing
  std::size_t served = 0;
  std::size_t counted = 0;  // heap bytes of `in` that the gate counts for it while parked
  // The tail of an answer made on the gate's thread that the socket did not take at once: copied
  // bytes (the head), then a view of the body that `unsent_owner` keeps alive, so that a slow
  // reader of a cached rock holds a reference, not a copy. A worker sends it, then closes the
  // connection if close_after_unsent.
  std::string unsent;
  std::string_view unsent_body;
  std::shared_ptr<const void> unsent_owner;
  bool close_after_unsent = false;
  bool has_unsent() const { return !unsent.empty() || !unsent_body.empty(); }
  void drop_unsent() {
    std::string().swap(unsent);
    unsent_body = {};
    unsent_owner.reset();
  }
  std::string remote_ip, local_ip;
  int remote_port = 0, local_port = 0;

  std::size_t buffered() const { return in.size() - pos; }
  // Whether a header line of the (complete) head is longer than httplib takes. httplib answers
  // those with the same bare 400 as a malformed header, so the gate tells them apart: 431 here.
  bool has_long_header_line(std::size_t limit) const {
    const std::string_view head(in.data() + pos, in.size() - pos);
    const std::size_t end = std::min(head.find("\r\n\r\n"), head.find("\n\n"));
    std::size_t start = head.find('\n');  // the request line is httplib's (414 beyond 8 KiB)
    while (start != std::string_view::npos && start < end) {
      const std::size_t next = head.find('\n', start + 1);
      if ((next == std::string_view::npos ? head.size() : next) - start > limit) return true;
      start = next;
    }
    return false;
  }
  // Whether the unconsumed bytes hold a whole request head (a blank line ends it).
  bool head_complete() {
    const std::size_t from = pos + (scanned > 3 ? scanned - 3 : 0);
    scanned = buffered();
    const std::string_view rest(in.data() + from, in.size() - from);
    return rest.find("\r\n\r\n") != std::string_view::npos || rest.find("\n\n") != std::string_view::npos;
  }
  void compact() {
    in.erase(0, pos);
    pos = 0;
    scanned = 0;
  }
};

// httplib's view of a connection while a worker serves it: reads come from the connection's
// buffer first, writes gather in a response buffer and leave in as few sends as possible. On the
// gate's thread (`on_gate`) it never waits: reads end with the buffer, and what the socket does
// not take at once goes to the connection's `unsent` for a worker.
class GateStream final : public httplib::Stream {
 public:
  GateStream(Connection& c, const GateConfig& config, bool on_gate = false)
      : c_(c), config_(config), on_gate_(on_gate) {}

  // A half-closed client (peer_done) is still writable: it waits for its answer.
  bool is_readable() const override {
    return c_.buffered() > 0 || (!on_gate_ && wait_for(c_.fd, POLLIN, config_.read_timeout));
  }
  bool is_writable() const override {
    return !broken_ && (on_gate_ || wait_for(c_.fd, POLLOUT, config_.write_timeout));
  }

  ssize_t read(char* ptr, size_t size) override {
    if (c_.buffered() > 0) {
      const std::size_t n = std::min(size, c_.buffered());
      std::memcpy(ptr, c_.in.data() + c_.pos, n);
      c_.pos += n;
      return static_cast<ssize_t>(n);
    }
    if (on_gate_ || c_.peer_done || !wait_for(c_.fd, POLLIN, config_.read_timeout)) return -1;
    ssize_t n;
    do n = recv(c_.fd, ptr, size, 0);
    while (n < 0 && errno == EINTR);
    if (n == 0) c_.peer_done = true;
    return n;
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (t_inline.deferred) return static_cast<ssize_t>(size);  // a worker answers this request
    if (broken_) return -1;
    // Small writes (the head, chunk framing) gather; a body goes out from its own buffer, after
    // whatever gathered, in the same sendmsg: no copy of the body, one call for head and body.
    if (size <= kSmallWrite && out_.size() + size <= kCoalesceBytes) {
      out_.append(ptr, size);
      return static_cast<ssize_t>(size);
    }
    iovec iov[2] = {{out_.data(), out_.size()}, {const_cast<char*>(ptr), size}};
    const bool ok = on_gate_ ? send_or_keep(iov, 2) : send_all(c_.fd, iov, 2, config_.write_timeout);
    out_.clear();
    if (!ok) broken_ = true;
    return ok ? static_cast<ssize_t>(size) : -1;
  }

  // Sends what is still buffered; false when the client stopped taking bytes.
  bool flush() {
    if (!out_.empty() && !broken_ && !t_inline.deferred) {
      iovec iov{out_.data(), out_.size()};
      if (!(on_gate_ ? send_or_keep(&iov, 1) : send_all(c_.fd, &iov, 1, config_.write_timeout))) broken_ = true;
      out_.clear();
    }
    return !broken_;
  }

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
  // On the gate: sends what the socket takes now and keeps the rest, in order, for a worker. The
  // body (the last, large part) is kept by reference when its owner is known, else copied.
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
      if (i == count - 1 && iov[i].iov_len > kSmallWrite && t_inline.owner) {
        c_.unsent_body = rest;
        c_.unsent_owner = t_inline.owner;
      } else {
        c_.unsent.append(rest);
      }
    }
    return true;
  }

  Connection& c_;
  const GateConfig& config_;
  const bool on_gate_;
  std::string out_;
  bool broken_ = false;
};

// Whether a complete head may be answered on the gate's thread: a GET or HEAD that announces no
// body, on a path the filter takes. Header names are matched without regard to case.
bool inline_candidate(const Connection& c, const std::function<bool(std::string_view, std::string_view)>& filter) {
  if (!filter) return false;
  const std::string_view head(c.in.data() + c.pos, c.buffered());
  const std::size_t line_end = head.find("\r\n");
  if (line_end == std::string_view::npos) return false;
  const std::string_view line = head.substr(0, line_end);
  const std::size_t sp1 = line.find(' '), sp2 = line.rfind(' ');
  if (sp1 == std::string_view::npos || sp2 <= sp1) return false;
  const std::string_view method = line.substr(0, sp1), target = line.substr(sp1 + 1, sp2 - sp1 - 1);
  if (method != "GET" && method != "HEAD") return false;
  const std::size_t end = head.find("\r\n\r\n");
  if (end == std::string_view::npos) return false;  // a bare-LF head: httplib's own path
  for (std::size_t at = line_end + 2; at < end;) {
    const std::size_t next = head.find("\r\n", at);
    const std::string_view h = head.substr(at, next - at);
    auto starts = [&](std::string_view name) {
      if (h.size() < name.size()) return false;
      for (std::size_t i = 0; i < name.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(h[i])) != name[i]) return false;
      return true;
    };
    if (starts("content-length:") || starts("transfer-encoding:")) return false;
    at = next + 2;
  }
  return filter(method, target.substr(0, target.find('?')));
}

}  // namespace

class GatedServer::Gate {
 public:
  Gate(GatedServer& server, const GateConfig& config) : server_(server), config_(config) {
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
    if (open_.load() >= config_.max_connections || draining_) {
      ++refused_;
      const std::string answer = canned_answer(
          503,
          draining_ ? "rockd is shutting down"
                    : "too many open connections (at most " + std::to_string(config_.max_connections) + ")",
          true);
      [[maybe_unused]] const ssize_t n = send(fd, answer.data(), answer.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      shutdown(fd, SHUT_WR);
      // Drop what the client already sent: closing with unread bytes would reset the connection
      // and could destroy the answer before the client reads it.
      char sink[4096];
      for (int i = 0; i < 16 && recv(fd, sink, sizeof sink, MSG_DONTWAIT) > 0; ++i) {
      }
      close(fd);
      return;
    }
    ++open_;
    fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
    const int one = 1;
    setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    if (config_.send_buffer_bytes > 0)
      setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &config_.send_buffer_bytes, sizeof config_.send_buffer_bytes);
    auto c = std::make_unique<Connection>(fd);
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
    s.served_inline = served_inline_.load();
    s.deferred = deferred_.load();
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
    for (auto& c : batch) {
      if (draining_ && c->idle) {
        finish(std::move(c));
      } else if (c->buffered() > 0 && c->head_complete()) {
        ready(std::move(c));  // a pipelined request, already here
      } else {
        park(std::move(c));
      }
    }
    if (!draining_) return;
    // Idle keep-alive connections close; the others may still send their request.
    for (auto it = parked_.begin(); it != parked_.end();) {
      if (it->first->idle && !it->first->lingering) {
        unpark(it->first);
        parked_bytes_ -= it->first->counted;
        it->first->counted = 0;
        finish(std::move(it->second));
        it = parked_.erase(it);
      } else {
        ++it;
      }
    }
    publish();
  }

  void park(std::unique_ptr<Connection> c) {
    epoll_event ev{};
    // Edge-triggered: an event per arrival of new bytes, each read until the socket is empty.
    ev.events = EPOLLIN | EPOLLRDHUP | EPOLLET;
    ev.data.ptr = c.get();
    if (epoll_ctl(epoll_, EPOLL_CTL_ADD, c->fd, &ev) != 0) return finish(std::move(c));
    Connection* raw = c.get();
    recount(raw);
    parked_.emplace(raw, std::move(c));
    publish();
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

  void unpark(Connection* c) { epoll_ctl(epoll_, EPOLL_CTL_DEL, c->fd, nullptr); }

  std::unique_ptr<Connection> take_parked(Connection* c) {
    unpark(c);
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
    char buf[16384];
    bool eof = false;
    for (;;) {
      const ssize_t n = recv(c->fd, buf, sizeof buf, MSG_DONTWAIT);
      if (n > 0) {
        if (!c->lingering) c->in.append(buf, static_cast<std::size_t>(n));
        if (c->buffered() > config_.max_head_bytes) break;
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
    if (c->buffered() > 0 && c->idle) {  // a keep-alive connection starts its next request
      c->idle = false;
      c->deadline = Clock::now() + config_.head_timeout;
    }
    if (c->head_complete()) {
      c->peer_done = eof;
      if (inline_candidate(*c, server_.inline_filter_)) return serve_inline(c);
      return ready(take_parked(c));
    }
    if (c->buffered() > config_.max_head_bytes) {
      ++oversize_;
      return answer_and_linger(
          c,
          canned_answer(
              431, "the request head is larger than " + std::to_string(config_.max_head_bytes / 1024) + " KiB", false));
    }
    if (eof) return finish(take_parked(c));  // gone before finishing its request
    if (parked_bytes_ > config_.max_waiting_bytes) {
      ++refused_;
      return answer_and_linger(c, canned_answer(503, "rockd holds too many unfinished request heads; retry", true));
    }
  }

  // Answers the complete heads of a parked connection on this thread while they are inline
  // candidates; the first one a handler defers (or that is no candidate) goes to a worker. The
  // connection stays registered with epoll throughout.
  void serve_inline(Connection* c) {
    for (int round = 0; round < kInlineRounds; ++round) {
      if (c->has_long_header_line(kHeaderLineBytes)) break;
      if (round > 0 && !inline_candidate(*c, server_.inline_filter_)) break;  // the first: the caller's check
      const std::size_t start = c->pos;
      const bool last = draining_ || stopping_ || c->served + 1 >= config_.keep_alive_max;
      bool closed = false, ok, sent, deferred;
      {
        t_inline = {true, false, nullptr};
        GateStream stream(*c, config_, true);
        ok = server_.process_request(stream, last, closed, nullptr);
        sent = stream.flush();
        deferred = t_inline.deferred;
        t_inline = {};
      }
      if (deferred) {
        ++deferred_;
        c->pos = start;  // the request, untouched, for a worker
        c->scanned = 0;
        c->drop_unsent();
        break;
      }
      ++served_inline_;
      ++c->served;
      c->compact();
      const bool done = !ok || !sent || closed || last;
      if (c->has_unsent()) {  // the socket is full: a worker sends the rest, then goes on
        c->close_after_unsent = done;
        return dispatch(take_parked(c));
      }
      if (done) return finish(take_parked(c));
      if (c->peer_done && !(c->buffered() > 0 && c->head_complete())) return finish(take_parked(c));
      c->idle = c->buffered() == 0;
      c->deadline = Clock::now() + (c->idle ? config_.keep_alive_timeout : config_.head_timeout);
      if (c->idle) {
        std::string().swap(c->in);
        recount(c);
        return;  // parked, waiting for its next request
      }
      recount(c);
      if (!c->head_complete()) return;  // the start of a pipelined request: parked until the rest
    }
    ready(take_parked(c));
  }

  // A connection with a complete head: to a worker, unless a header line is over httplib's limit.
  void ready(std::unique_ptr<Connection> c) {
    if (!c->has_long_header_line(kHeaderLineBytes)) return dispatch(std::move(c));
    ++oversize_;
    Connection* raw = c.get();
    park(std::move(c));
    if (parked_.count(raw))
      answer_and_linger(
          raw, canned_answer(431, "a request header line is longer than " + std::to_string(kHeaderLineBytes) + " bytes",
                             false));
  }

  // Writes a gate answer (408, 431), closes the sending side and keeps reading until the client
  // closes too or the linger time passes.
  void answer_and_linger(Connection* c, const std::string& answer) {
    [[maybe_unused]] const ssize_t n = send(c->fd, answer.data(), answer.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    shutdown(c->fd, SHUT_WR);
    c->lingering = true;
    std::string().swap(c->in);  // its memory goes back now, not when the linger ends
    recount(c);
    publish();
    c->pos = 0;
    c->scanned = 0;
    c->deadline = Clock::now() + kLinger;
  }

  void sweep(Clock::time_point now) {
    std::vector<Connection*> expired;
    for (const auto& [c, owned] : parked_)
      if (now >= c->deadline) expired.push_back(c);
    for (Connection* c : expired) {
      if (c->lingering || c->idle || c->buffered() == 0) {
        finish(take_parked(c));  // nothing asked, nothing to answer
      } else {
        ++head_timeouts_;
        answer_and_linger(c, canned_answer(408, "the request head did not arrive in time", false));
      }
    }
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
    if (c->has_unsent()) {  // the end of an answer the gate made: first that, then the rest
      iovec iov[2] = {{c->unsent.data(), c->unsent.size()},
                      {const_cast<char*>(c->unsent_body.data()), c->unsent_body.size()}};
      const bool sent = send_all(c->fd, iov, 2, config_.write_timeout);
      c->drop_unsent();
      if (!sent || c->close_after_unsent || stopping_) return finish(std::move(c));
      if (!(c->buffered() > 0 && c->head_complete())) return keep_alive(std::move(c));
    }
    GateStream stream(*c, config_);
    // A client that half-closed may have pipelined more requests: each is answered, then the
    // connection closes (its answers end at their Content-Length, so no Connection: close needed).
    const bool last = draining_ || stopping_ || c->served + 1 >= config_.keep_alive_max;
    bool closed = false;
    const bool ok = server_.process_request(stream, last, closed, nullptr);
    const bool sent = stream.flush();
    ++c->served;
    c->compact();
    if (!ok || !sent || closed || last || stopping_) return finish(std::move(c));
    keep_alive(std::move(c));
  }

  // After an answer on a connection that stays open: back to the gate, to wait for (or read the
  // rest of) its next request.
  void keep_alive(std::unique_ptr<Connection> c) {
    if (c->peer_done && !(c->buffered() > 0 && c->head_complete())) return finish(std::move(c));
    c->idle = c->buffered() == 0;
    if (c->idle) std::string().swap(c->in);  // an idle connection waits with no buffer at all
    c->deadline = Clock::now() + (c->idle ? config_.keep_alive_timeout : config_.head_timeout);
    hand_to_gate(std::move(c));
  }

  GatedServer& server_;
  const GateConfig& config_;
  int epoll_ = -1, wake_ = -1;
  std::atomic<bool> stopping_{false}, draining_{false};
  std::atomic<std::size_t> open_{0}, waiting_{0};
  std::atomic<std::uint64_t> accepted_{0}, refused_{0}, head_timeouts_{0}, oversize_{0}, served_inline_{0},
      deferred_{0};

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
  set_payload_max_length(64 * 1024);  // bodies are refused anyway; bound what is read first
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

bool GatedServer::serving_inline() { return t_inline.active; }

void GatedServer::defer_to_worker() {
  if (t_inline.active) t_inline.deferred = true;
}

void GatedServer::keep_until_sent(std::shared_ptr<const void> owner) {
  if (t_inline.active) t_inline.owner = std::move(owner);
}

bool GatedServer::deferred() { return t_inline.deferred; }

bool GatedServer::process_and_close_socket(socket_t sock) {
  gate_->admit(sock);
  return true;
}

}  // namespace rockd
