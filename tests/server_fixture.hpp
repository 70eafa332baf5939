// A real rockd service on an ephemeral loopback port, started in-process for each test.
#pragma once

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <utility>

#include "rockd/service.hpp"

namespace rockd::test {

// A client socket on loopback, closed on destruction.
class Socket {
 public:
  // receive_buffer > 0: SO_RCVBUF before connecting, for a client that takes bytes slowly.
  explicit Socket(int port, int timeout_s = 10, int receive_buffer = 0) : fd_(socket(AF_INET, SOCK_STREAM, 0)) {
    if (receive_buffer > 0) setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port));
    inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
    timeval tv{timeout_s, 0};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    connected_ = connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~Socket() {
    if (fd_ >= 0) close(fd_);
  }
  Socket(Socket&& o) noexcept : fd_(o.fd_), connected_(o.connected_), pending_(std::move(o.pending_)) { o.fd_ = -1; }
  bool connected() const { return connected_; }
  bool send_all(const std::string& bytes) {
    std::size_t sent = 0;
    while (sent < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<std::size_t>(n);
    }
    return true;
  }
  void half_close() { shutdown(fd_, SHUT_WR); }
  // Whether any answer has started to arrive, without waiting.
  bool has_bytes() const {
    pollfd p{fd_, POLLIN, 0};
    return !pending_.empty() || (poll(&p, 1, 0) > 0 && (p.revents & POLLIN));
  }
  // Everything until the server closes (or the timeout).
  std::string read_all() {
    std::string out;
    char buf[65536];
    ssize_t n;
    while ((n = recv(fd_, buf, sizeof buf, 0)) > 0) out.append(buf, static_cast<std::size_t>(n));
    return out;
  }
  // One response: the head, then Content-Length bytes. Bytes of the next response that came in
  // the same read (pipelined answers may share a segment) wait for the next call.
  std::string read_response() {
    std::string& out = pending_;
    char buf[65536];
    for (;;) {
      const auto head_end = out.find("\r\n\r\n");
      if (head_end != std::string::npos) {
        std::size_t length = 0;
        if (const auto cl = out.find("Content-Length: "); cl != std::string::npos && cl < head_end)
          length = std::stoul(out.substr(cl + 16));
        if (out.size() >= head_end + 4 + length) {
          std::string one = out.substr(0, head_end + 4 + length);
          out.erase(0, one.size());
          return one;
        }
      }
      const ssize_t n = recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) return std::exchange(out, {});
      out.append(buf, static_cast<std::size_t>(n));
    }
  }

 private:
  int fd_;
  bool connected_ = false;
  std::string pending_;
};

class RunningServer {
 public:
  explicit RunningServer(ServiceConfig config = {}, std::shared_ptr<rock::render::RenderPool> renderer = nullptr,
                         const std::function<void(GateConfig&)>& adjust_gate = {}) {
    config.access_log = false;
    GateConfig gate = gate_config(config);
    if (adjust_gate) adjust_gate(gate);
    server_ = std::make_unique<GatedServer>(gate);
    service_ = std::make_unique<RockService>(config, std::move(renderer));
    service_->install(*server_);
    port_ = server_->bind_to_any_port("127.0.0.1");
    server_->widen_listen_backlog();
    thread_ = std::thread([this] { server_->listen_after_bind(); });
    while (!server_->is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ~RunningServer() {
    server_->stop();
    thread_.join();
  }
  int port() const { return port_; }
  RockService& service() { return *service_; }
  GatedServer& server() { return *server_; }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port_);
    c.set_read_timeout(30, 0);
    c.set_decompress(false);  // see the bytes on the wire
    c.set_keep_alive(true);   // one connection: requests are counted in order
    return c;
  }

  // Sends raw bytes and returns one response (for requests a client library won't make).
  std::string raw(const std::string& request) const {
    Socket s(port_, 5);
    if (!s.connected() || !s.send_all(request)) return {};
    return s.read_response();  // no half-close: the server may keep the connection
  }

 private:
  std::unique_ptr<RockService> service_;
  std::unique_ptr<GatedServer> server_;  // after the service: its workers stop before it goes
  std::thread thread_;
  int port_ = 0;
};

}  // namespace rockd::test
