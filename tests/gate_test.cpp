// The connection gate, through a real rockd on loopback: idle and slow clients hold no worker,
// heads have a deadline and a size limit, the connection cap refuses clearly, a half-closed or
// pipelined request is answered, and mutated raw requests always get a well-formed answer.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "rock/random.hpp"
#include "server_fixture.hpp"

namespace rockd {
namespace {

using test::RunningServer;
using test::Socket;
using Clock = std::chrono::steady_clock;

int status_of(const std::string& response) {
  return response.size() >= 12 && response.starts_with("HTTP/1.1 ") ? std::stoi(response.substr(9, 3)) : 0;
}

std::string get(const std::string& target) { return "GET " + target + " HTTP/1.1\r\nHost: x\r\n\r\n"; }

// Milliseconds to a complete answer from a fresh connection.
double answer_ms(int port, const std::string& target, int* status) {
  const auto start = Clock::now();
  Socket s(port);
  s.send_all(get(target));
  *status = status_of(s.read_response());
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

void raise_file_limit() {
  rlimit files{};
  getrlimit(RLIMIT_NOFILE, &files);
  files.rlim_cur = files.rlim_max;
  setrlimit(RLIMIT_NOFILE, &files);
}

TEST(Gate, TwoThousandIdleOrSlowConnectionsHoldNoWorker) {
  raise_file_limit();
  rlimit files{};
  getrlimit(RLIMIT_NOFILE, &files);
  if (files.rlim_cur < 4300)
    GTEST_SKIP() << "needs 4,300 file descriptors (client and server side), have " << files.rlim_cur;
  ServiceConfig config;
  config.threads = 4;  // fewer workers than clients by far
  config.read_timeout_s = 60;
  RunningServer s(config);
  int status = 0;
  answer_ms(s.port(), "/rock?seed=7&iterations=3", &status);  // cached from now on
  ASSERT_EQ(status, 200);

  std::vector<Socket> clients;
  for (int i = 0; i < 2000; ++i) {
    Socket c(s.port());
    ASSERT_TRUE(c.connected()) << i;
    if (i % 2 == 1) c.send_all("GET /rock?seed=" + std::to_string(i) + " HTTP/1.1\r\nHo");  // half a head
    clients.push_back(std::move(c));
  }
  for (int i = 0; i < 1000 && s.server().gate_stats().open < 2000; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  // A few of them trickle a byte each.
  for (int round = 0; round < 3; ++round)
    for (int i = 1; i < 200; i += 2) clients[static_cast<std::size_t>(i)].send_all("s");

  // Generous bounds: the figure (a few milliseconds) is the benchmark's; this only shows the
  // workers are free, where httplib alone would make these wait out the read timeout.
  EXPECT_LT(answer_ms(s.port(), "/healthz", &status), 1000.0);
  EXPECT_EQ(status, 200);
  EXPECT_LT(answer_ms(s.port(), "/rock?seed=7&iterations=3", &status), 1000.0);
  EXPECT_EQ(status, 200);
  const GateStats g = s.server().gate_stats();
  EXPECT_GE(g.waiting, 2000u);
  EXPECT_GE(g.open, 2000u);
}

TEST(Gate, AnswersAHalfClosedRequest) {
  RunningServer s;
  Socket c(s.port());
  c.send_all(get("/rock?seed=3&iterations=2"));
  c.half_close();  // HTTP/1.0 tools and some proxies do this after the request
  const std::string out = c.read_all();
  EXPECT_EQ(status_of(out), 200);
  EXPECT_NE(out.find("model/gltf-binary"), std::string::npos);
  EXPECT_NE(out.find("glTF"), std::string::npos);  // the body came too
}

TEST(Gate, AnswersPipelinedRequestsInOrderOnOneConnection) {
  RunningServer s;
  Socket c(s.port());
  c.send_all(get("/healthz") + get("/rock.json?seed=1&iterations=1") + get("/nowhere"));
  EXPECT_EQ(status_of(c.read_response()), 200);
  const std::string json = c.read_response();
  EXPECT_EQ(status_of(json), 200);
  EXPECT_NE(json.find("\"triangles\""), std::string::npos);
  EXPECT_EQ(status_of(c.read_response()), 404);
}

// More pipelined bytes than one head may hold (100 requests of 7 KB in one send): the gate reads
// 48 KiB, answers what it holds, then reads the rest itself (an edge-triggered socket raises no
// new event for bytes already there). The previous gate answered 16 and waited for the timeout.
TEST(Gate, AnswersPipelinedRequestsBeyondOneHeadsWorthOfBytes) {
  RunningServer s;
  Socket c(s.port());
  const std::string one = "GET /healthz HTTP/1.1\r\nHost: x\r\nX-Pad: " + std::string(7000, 'p') + "\r\n\r\n";
  std::string all;
  for (int i = 0; i < 100; ++i) all += one;
  ASSERT_TRUE(c.send_all(all));
  for (int i = 0; i < 100; ++i) ASSERT_EQ(status_of(c.read_response()), 200) << "answer " << i;
}

TEST(Gate, KeepsAConnectionAliveBetweenRequests) {
  RunningServer s;
  Socket c(s.port());
  for (int i = 0; i < 5; ++i) {
    c.send_all(get("/healthz"));
    EXPECT_EQ(status_of(c.read_response()), 200) << i;
  }
  EXPECT_EQ(s.server().gate_stats().accepted, 1u);
}

// The gate answers cached rocks on its own thread: with the only worker busy making a rock (an
// OBJ at 327,680 triangles, gzipped: a second or so), a cached one is answered at once, and the
// rock being made is not. Requests are recorded once, where they are served.
TEST(Gate, CachedHitsNeedNoWorker) {
  ServiceConfig config;
  config.threads = 1;
  RunningServer s(config);
  int status = 0;
  answer_ms(s.port(), "/rock?seed=7&iterations=3", &status);  // cached from now on
  ASSERT_EQ(status, 200);
  const GateStats before = s.server().gate_stats();

  Socket slow(s.port());
  slow.send_all("GET /rock?seed=8&iterations=7&format=obj HTTP/1.1\r\nHost: x\r\nAccept-Encoding: gzip\r\n\r\n");
  for (int i = 0; i < 400 && s.server().gate_stats().deferred == before.deferred; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(s.server().gate_stats().deferred, before.deferred + 1) << "the miss went to the worker";

  Socket hit(s.port());
  hit.send_all(get("/rock?seed=7&iterations=3"));
  const std::string answer = hit.read_response();
  EXPECT_EQ(status_of(answer), 200);
  EXPECT_NE(answer.find("X-Cache: HIT"), std::string::npos);
  EXPECT_FALSE(slow.has_bytes()) << "the rock being made was answered before the cached one";
  // (counted just after its bytes left)
  for (int i = 0; i < 400 && s.server().gate_stats().served_inline == before.served_inline; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(s.server().gate_stats().served_inline, before.served_inline + 1);

  EXPECT_EQ(status_of(slow.read_response()), 200);
  EXPECT_EQ(s.server().gate_stats().deferred, before.deferred + 1);
  const std::string metrics = s.raw(get("/metrics"));
  EXPECT_NE(metrics.find("rockd_requests_total{route=\"/rock\",status=\"200\"} 3\n"), std::string::npos)
      << "each request counted once: " << metrics.substr(0, 2000);
}

// A client that reads a cached answer slowly gets all of it, in order, from a worker that sends
// what its socket did not take at once; meanwhile the gate goes on answering everyone else.
// (Small socket buffers on both sides, so that the gate's one send cannot take the answer.)
TEST(Gate, ASlowReaderOfAHitGetsEveryByteAndHoldsNoOneUp) {
  ServiceConfig config;
  config.threads = 1;
  RunningServer s(config, nullptr, [](GateConfig& g) { g.send_buffer_bytes = 8192; });
  const std::string target = "/rock?seed=5&iterations=5&compress=quantize";  // 248,812 bytes, sent inline
  const std::string expected = s.raw(get(target));
  ASSERT_EQ(status_of(expected), 200);

  const std::string small = "/rock?seed=5&iterations=1";  // fits the small socket buffer
  ASSERT_EQ(status_of(s.raw(get(small))), 200);

  Socket slow(s.port(), 10, 4096);
  slow.send_all(get(target));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));  // it reads nothing yet
  // The only worker now waits for the slow reader to take the rest; the gate still answers.
  int status = 0;
  EXPECT_LT(answer_ms(s.port(), "/healthz", &status), 1000.0);
  EXPECT_EQ(status, 200);
  EXPECT_LT(answer_ms(s.port(), small, &status), 1000.0);
  EXPECT_EQ(status, 200);

  std::string got = slow.read_response();
  const auto body = [](const std::string& r) { return r.substr(r.find("\r\n\r\n") + 4); };
  ASSERT_EQ(status_of(got), 200);
  EXPECT_EQ(body(got).size(), body(expected).size());
  EXPECT_TRUE(body(got) == body(expected)) << "the bytes of the slow answer differ";
  slow.send_all(get("/healthz"));  // and the connection is still good for the next request
  EXPECT_EQ(status_of(slow.read_response()), 200);
}

// Answers too large for the gate's own thread are made and begun by a worker; what the socket does
// not take, the gate writes as the client reads. So readers that take nothing for a while hold
// no worker: with one worker and three stalled readers of a megabyte each, a cold miss is
// answered at once, and each reader still gets every byte.
TEST(Gate, StalledReadersOfLargeAnswersHoldNoWorker) {
  ServiceConfig config;
  config.threads = 1;
  RunningServer s(config, nullptr, [](GateConfig& g) { g.send_buffer_bytes = 8192; });
  const std::string target = "/rock?seed=5&iterations=6";  // about 1 MB: a worker's answer
  const std::string expected = s.raw(get(target));
  ASSERT_EQ(status_of(expected), 200);
  ASSERT_GT(expected.size(), 512u << 10);

  std::vector<Socket> stalled;
  for (int i = 0; i < 3; ++i) {
    stalled.emplace_back(s.port(), 10, 4096);
    stalled.back().send_all(get(target));
  }
  for (int i = 0; i < 400 && s.server().gate_stats().writing < 3; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(s.server().gate_stats().writing, 3u) << "the gate writes the three answers";

  int status = 0;
  EXPECT_LT(answer_ms(s.port(), "/rock?seed=77&iterations=2", &status), 2000.0) << "the worker is free";
  EXPECT_EQ(status, 200);
  for (auto& reader : stalled) {
    const std::string got = reader.read_response();
    const auto body = [](const std::string& r) { return r.substr(r.find("\r\n\r\n") + 4); };
    EXPECT_EQ(body(got).size(), body(expected).size());
    EXPECT_TRUE(body(got) == body(expected)) << "the bytes of a stalled reader's answer differ";
  }
}

TEST(Gate, AnIncompleteHeadGets408AtTheDeadline) {
  ServiceConfig config;
  config.read_timeout_s = 1;
  RunningServer s(config);
  Socket c(s.port());
  const auto start = Clock::now();
  c.send_all("GET /rock HTTP/1.1\r\nHost: x\r\n");
  const std::string out = c.read_all();
  const auto waited = Clock::now() - start;
  EXPECT_EQ(status_of(out), 408);
  EXPECT_NE(out.find("application/problem+json"), std::string::npos);
  EXPECT_GE(waited, std::chrono::milliseconds(900));
  EXPECT_LT(waited, std::chrono::seconds(3));
  EXPECT_EQ(s.server().gate_stats().head_timeouts, 1u);
  // A connection that sends nothing is closed quietly at the same deadline.
  Socket idle(s.port());
  EXPECT_EQ(idle.read_all(), "");
}

TEST(Gate, HeaderLimitsAnswer431BeyondThemAndOnlyThen) {
  RunningServer s;
  auto status = [&](const std::string& headers) {
    Socket c(s.port());
    c.send_all("GET /healthz HTTP/1.1\r\nHost: x\r\n" + headers + "\r\n");
    return status_of(c.read_response());
  };
  auto lines = [](int n, std::size_t value_bytes) {
    std::string out;
    for (int i = 0; i < n; ++i) out += "X-H" + std::to_string(i) + ": " + std::string(value_bytes, 'v') + "\r\n";
    return out;
  };
  // Count: Host + 99 = 100 headers pass, one more is 431.
  EXPECT_EQ(status(lines(99, 4)), 200);
  EXPECT_EQ(status(lines(100, 4)), 431);
  // One line: 8,192 bytes with its CRLF pass (httplib's limit), one more is 431, not 400.
  EXPECT_EQ(status("X-B: " + std::string(8192 - 7, 'a') + "\r\n"), 200);
  EXPECT_EQ(status("X-B: " + std::string(8193 - 7, 'a') + "\r\n"), 431);
  // Total: 31 KiB passes, 33 KiB is 431 (rockd's limit), 60 KiB never reaches a worker (the gate's).
  EXPECT_EQ(status(lines(31, 1000)), 200);
  EXPECT_EQ(status(lines(33, 1000)), 431);
  EXPECT_EQ(status(lines(60, 1000)), 431);
  // Malformed is 400, not 431: only size makes a 431.
  Socket bad(s.port());
  bad.send_all("GARBAGE\r\n\r\n");
  EXPECT_EQ(status_of(bad.read_response()), 400);
}

TEST(Gate, RefusesConnectionsBeyondTheCapWith503) {
  ServiceConfig config;
  config.max_connections = 8;
  RunningServer s(config);
  {
    std::vector<Socket> idle;
    for (int i = 0; i < 8; ++i) idle.emplace_back(s.port());
    for (int i = 0; i < 200 && s.server().gate_stats().open < 8; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    Socket extra(s.port());
    const std::string out = extra.read_all();
    EXPECT_EQ(status_of(out), 503);
    EXPECT_NE(out.find("Retry-After: 1"), std::string::npos);
    EXPECT_NE(out.find("at most 8"), std::string::npos);
    EXPECT_EQ(s.server().gate_stats().refused, 1u);
  }
  // Once they close, new clients are served again.
  for (int i = 0; i < 200 && s.server().gate_stats().open > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  int status = 0;
  answer_ms(s.port(), "/healthz", &status);
  EXPECT_EQ(status, 200);
}

TEST(Gate, UnfinishedHeadsTogetherStayWithinTheirByteLimit) {
  ServiceConfig config;
  config.max_waiting_head_bytes = 256 * 1024;
  RunningServer s(config);
  // Connections that each send 40 KiB of a head (under the 48 KiB per head) and stop.
  std::vector<Socket> slow;
  const std::string part = "GET /rock HTTP/1.1\r\nHost: x\r\nX-Pad: " + std::string(40 * 1024, 'p');
  int refused = 0;
  for (int i = 0; i < 12; ++i) {
    slow.emplace_back(s.port());
    slow.back().send_all(part);
    for (int k = 0; k < 100 && s.server().gate_stats().waiting < static_cast<std::size_t>(i + 1 - refused); ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (s.server().gate_stats().refused > static_cast<std::uint64_t>(refused)) ++refused;
  }
  EXPECT_GT(refused, 0);
  // The gate decides before it publishes, so no reader sees the total above the limit.
  EXPECT_LE(s.server().gate_stats().waiting_bytes, config.max_waiting_head_bytes);
  // The refused ones were told why.
  const std::string answer = slow.back().read_all();
  EXPECT_EQ(status_of(answer), 503) << answer.substr(0, 200);
  EXPECT_NE(answer.find("unfinished request heads"), std::string::npos);
  // A complete request still goes through at once: it never waits in the gate.
  int status = 0;
  answer_ms(s.port(), "/healthz", &status);
  EXPECT_EQ(status, 200);
}

TEST(Gate, MutatedRawRequestsGetAWellFormedAnswerFromAKnownSet) {
  ServiceConfig config;
  config.read_timeout_s = 1;  // a mutation may leave the head unfinished: 408 after a second
  RunningServer s(config);
  const std::vector<std::string> seeds = {
      get("/rock?seed=1&iterations=2"),
      "GET /rock.json?preset=pebble HTTP/1.1\r\nHost: x\r\nAccept: */*\r\nIf-None-Match: \"abc\"\r\n\r\n",
      "HEAD /rock?format=obj&iterations=1 HTTP/1.0\r\nAccept-Encoding: gzip\r\n\r\n",
      "GET /healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n",
      "OPTIONS /rock HTTP/1.1\r\nHost: x\r\nOrigin: http://a\r\n\r\n",
  };
  const std::set<int> allowed = {200, 204, 304, 400, 404, 405, 408, 414, 431, 501, 503, 505};
  const char alphabet[] = " \r\n:/?=&%\t\x7f\x80\xffGHTP1.0aZ";
  rock::Rng rng(20261213);
  std::map<int, int> seen;
  for (int i = 0; i < 240; ++i) {
    std::string r = seeds[rng.below(static_cast<std::uint32_t>(seeds.size()))];
    const int edits = 1 + static_cast<int>(rng.below(3));
    for (int e = 0; e < edits; ++e) {
      // Mutate before the blank line that ends the head, so most heads still end.
      const std::size_t at = rng.below(static_cast<std::uint32_t>(r.size() - 4));
      const char ch = alphabet[rng.below(sizeof alphabet - 1)];
      switch (rng.below(3)) {
        case 0:
          r[at] = ch;
          break;
        case 1:
          r.insert(at, 1, ch);
          break;
        default:
          r.erase(at, 1);
          break;
      }
    }
    Socket c(s.port(), 5);
    c.send_all(r);
    const std::string out = c.read_response();
    const int status = status_of(out);
    ++seen[status];
    EXPECT_NE(status, 0) << "no answer to " << ::testing::PrintToString(r);
    EXPECT_TRUE(allowed.count(status)) << status << " for " << ::testing::PrintToString(r);
    EXPECT_NE(status, 431) << "431 for a head of " << r.size() << " bytes: " << ::testing::PrintToString(r);
  }
  std::string summary;
  for (const auto& [status, n] : seen) summary += " " + std::to_string(status) + ":" + std::to_string(n);
  std::printf("answers by status (0 = none):%s\n", summary.c_str());
  // Still serving.
  int status = 0;
  answer_ms(s.port(), "/healthz", &status);
  EXPECT_EQ(status, 200);
}

}  // namespace
}  // namespace rockd
