// The handlers called without sockets (as cpp-httplib's own fuzzer calls its request handler):
// thousands of mutated queries, each answered with a known status and, for errors, problem+json
// naming a parameter — never an exception, a crash or a hang.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "rock/random.hpp"
#include "rockd/service.hpp"

namespace rockd {
namespace {

const char* const kSeeds[] = {
    "/rock?seed=42&iterations=3",
    "/rock?preset=chunky&format=obj",
    "/rock?method=chip&chips=8&rounds=2&unit=0.2",
    "/rock?base=cube&growth=0,2&squash_y=0.05,1&roughness=0.25&iterations=2",
    "/rock?normals=mix&mix=0.3&size=1000",
    "/rock.json?preset=slab&box=1,0.5,0.2&unit=0.3",
    "/rock/preview.png?width=64&height=64&shader=green",
};
const char kAlphabet[] = "=&,.%-+0123456789abcdefxyzEeinfNaN _/?#\x01\xff";

std::string mutate(std::string s, rock::Rng& rng) {
  const int edits = 1 + static_cast<int>(rng.below(4));
  for (int e = 0; e < edits && !s.empty(); ++e) {
    const std::size_t at = rng.below(static_cast<std::uint32_t>(s.size()));
    const char c = kAlphabet[rng.below(sizeof kAlphabet - 1)];
    switch (rng.below(4)) {
      case 0:
        s[at] = c;
        break;
      case 1:
        s.insert(s.begin() + static_cast<std::ptrdiff_t>(at), c);
        break;
      case 2:
        s.erase(at, 1);
        break;
      default:
        s += "&" + s.substr(at, 12);
        break;  // repeats and fragments
    }
  }
  return s;
}

TEST(HandlerFuzz, MutatedQueriesGetAKnownStatusAndProblemJson) {
  ServiceConfig config;
  config.max_triangles = 6000;  // keeps every accepted rock small: this is about the answers
  config.access_log = false;
  RockService service(config);
  rock::Rng rng(2026);
  std::map<int, int> statuses;
  for (int i = 0; i < 3000; ++i) {
    httplib::Request req;
    req.method = "GET";
    req.target = mutate(kSeeds[rng.below(std::size(kSeeds))], rng);
    req.path = req.target.substr(0, req.target.find('?'));
    if (rng.below(4) == 0) req.headers.emplace("Accept", rng.below(2) ? "model/obj" : "text/html");
    if (rng.below(4) == 0) req.headers.emplace("Accept-Encoding", "gzip");
    httplib::Response res;
    rockd::RequestScope scope;  // as on a worker
    if (req.path == "/rock.json")
      service.handle_rock_json(req, res, scope);
    else if (req.path == "/rock/preview.png")
      service.handle_preview(req, res, scope);
    else
      service.handle_rock(req, res, scope);
    ++statuses[res.status];
    ASSERT_TRUE(res.status == 200 || res.status == 400 || res.status == 406 || res.status == 503)
        << req.target << " → " << res.status;
    if (res.status >= 400) {
      ASSERT_EQ(res.get_header_value("Content-Type"), "application/problem+json") << req.target;
      const auto j = nlohmann::json::parse(res.body);
      ASSERT_EQ(j["status"], res.status);
      if (res.status == 400) {
        ASSERT_TRUE(j.contains("param")) << req.target << " " << res.body;
      }
    }
  }
  EXPECT_GT(statuses[200], 100);
  EXPECT_GT(statuses[400], 500);
}

}  // namespace
}  // namespace rockd
