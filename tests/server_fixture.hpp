// A real rockd service on an ephemeral loopback port, started in-process for each test.
#pragma once

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <memory>
#include <string>
#include <thread>

#include "rockd/service.hpp"

namespace rockd::test {

class RunningServer {
 public:
  explicit RunningServer(ServiceConfig config = {}, std::shared_ptr<rock::render::RenderPool> renderer = nullptr) {
    config.access_log = false;
    server_ = std::make_unique<GatedServer>(gate_config(config));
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

  // Sends raw bytes and returns whatever comes back (for requests a client library won't make).
  std::string raw(const std::string& request) const {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<uint16_t>(port_));
    inet_pton(AF_INET, "127.0.0.1", &addr.sin_addr);
    timeval tv{5, 0};
    setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    std::string out;
    if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) {
      std::size_t sent = 0;
      while (sent < request.size()) {
        const ssize_t n = send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
        if (n <= 0) break;
        sent += static_cast<std::size_t>(n);
      }
      // no half-close: httplib treats a FIN before its answer as a gone client
      // Read one response: the head, then Content-Length bytes (the server may keep the connection).
      char buf[4096];
      ssize_t n;
      while ((n = recv(fd, buf, sizeof buf, 0)) > 0 && out.size() < (1 << 20)) {
        out.append(buf, static_cast<std::size_t>(n));
        const auto head_end = out.find("\r\n\r\n");
        if (head_end == std::string::npos) continue;
        std::size_t length = 0;
        if (const auto cl = out.find("Content-Length: "); cl != std::string::npos && cl < head_end)
          length = std::stoul(out.substr(cl + 16));
        if (out.size() >= head_end + 4 + length) break;
      }
    }
    close(fd);
    return out;
  }

 private:
  std::unique_ptr<RockService> service_;
  std::unique_ptr<GatedServer> server_;  // after the service: its workers stop before it goes
  std::thread thread_;
  int port_ = 0;
};

}  // namespace rockd::test
