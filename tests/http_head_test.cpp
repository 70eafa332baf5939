// The strict request head (rockd/http_head.hpp) as a pure function: what RFC 9112 refuses, with
// which status, and the canonical head httplib reads instead of the client's bytes.
#include "rockd/http_head.hpp"

#include <gtest/gtest.h>

#include <string>

namespace rockd::http {
namespace {

using namespace std::string_literals;

int status(const std::string& head) {
  const auto parsed = parse_head(head);
  return std::holds_alternative<Refusal>(parsed) ? std::get<Refusal>(parsed).status : 200;
}

Head head_of(const std::string& head) {
  auto parsed = parse_head(head);
  EXPECT_TRUE(std::holds_alternative<Head>(parsed)) << std::get<Refusal>(parsed).detail;
  return std::holds_alternative<Head>(parsed) ? std::get<Head>(parsed) : Head{};
}

TEST(HttpHead, AHeadEndsAtItsFirstEmptyLineWhateverItsLineEnds) {
  EXPECT_EQ(head_end("GET / HTTP/1.1\r\nHost: x\r\n\r\nrest"), 27u);
  EXPECT_EQ(head_end("GET / HTTP/1.1\nHost: x\n\nrest"), 24u);
  EXPECT_EQ(head_end("GET / HTTP/1.1\r\nHost: x\n\r\n"), 26u);
  EXPECT_EQ(head_end("GET / HTTP/1.1\r\nHost: x\r\n"), std::string::npos);
  // A head arriving in two parts: the search over the second resumes where the first stopped.
  for (const std::string h : {"GET / HTTP/1.1\r\nHost: x\r\n\r\n", "GET / HTTP/1.1\nHost: x\n\n"})
    for (std::size_t arrived = 0; arrived < h.size(); ++arrived) {
      ASSERT_EQ(head_end(std::string_view(h).substr(0, arrived)), std::string::npos);
      EXPECT_EQ(head_end(h, arrived), h.size()) << arrived;
    }
  EXPECT_EQ(leading_empty_lines("\r\n\nGET"), 3u);
}

TEST(HttpHead, TheCanonicalHeadIsWhatHttplibReads) {
  const Head h = head_of("GET http://rocks.example:9000/rock?seed=1 HTTP/1.1\nHost: other\nX-A:  a b \n\n");
  EXPECT_EQ(h.method, "GET");
  EXPECT_EQ(h.target, "/rock?seed=1");
  // The absolute-form's authority takes Host's place; CRLF lines; values trimmed.
  EXPECT_EQ(h.canonical, "GET /rock?seed=1 HTTP/1.1\r\nHost: rocks.example:9000\r\nX-A: a b\r\n\r\n");
  EXPECT_TRUE(h.keep_alive);
  EXPECT_FALSE(h.has_body);
  // Range, If-Range and Expect are not honoured, so httplib never sees them.
  EXPECT_EQ(head_of("GET / HTTP/1.1\r\nHost: x\r\nRange: bytes=0-1\r\nIf-Range: \"e\"\r\nExpect: 100-continue\r\n\r\n")
                .canonical,
            "GET / HTTP/1.1\r\nHost: x\r\n\r\n");
  EXPECT_EQ(head_of("GET http://x?a=1 HTTP/1.1\r\nHost: x\r\n\r\n").target, "/?a=1");
}

TEST(HttpHead, AConnectionStaysOpenOnlyWhenBothSidesMayKeepIt) {
  EXPECT_TRUE(head_of("GET / HTTP/1.1\r\nHost: x\r\n\r\n").keep_alive);
  EXPECT_FALSE(head_of("GET / HTTP/1.1\r\nHost: x\r\nConnection: Close\r\n\r\n").keep_alive);
  EXPECT_FALSE(head_of("GET / HTTP/1.1\r\nHost: x\r\nConnection: keep-alive, close\r\n\r\n").keep_alive);
  EXPECT_FALSE(head_of("GET / HTTP/1.0\r\n\r\n").keep_alive);
  const Head ten = head_of("GET / HTTP/1.0\r\nConnection: keep-alive\r\n\r\n");
  EXPECT_TRUE(ten.keep_alive);
  EXPECT_NE(ten.canonical.find("Connection: Keep-Alive\r\n"), std::string::npos);  // httplib's spelling
  // A body is never read, so its connection never serves another request.
  const Head body = head_of("POST /rock HTTP/1.1\r\nHost: x\r\nContent-Length: 007\r\n\r\n");
  EXPECT_TRUE(body.has_body);
  EXPECT_FALSE(body.keep_alive);
  EXPECT_NE(body.canonical.find("Content-Length: 7\r\n"), std::string::npos);
  EXPECT_NE(body.canonical.find("Connection: close\r\n"), std::string::npos);
  EXPECT_TRUE(head_of("GET / HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: Chunked\r\n\r\n").has_body);
  EXPECT_FALSE(head_of("GET / HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\n\r\n").has_body);
}

TEST(HttpHead, TheRequestLineIsMethodTargetVersionWithSingleSpaces) {
  EXPECT_EQ(status("GET  / HTTP/1.1\r\nHost: x\r\n\r\n"), 400);
  EXPECT_EQ(status("GET\t/ HTTP/1.1\r\nHost: x\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.1 \r\nHost: x\r\n\r\n"), 400);
  EXPECT_EQ(status("GET /\x01 HTTP/1.1\r\nHost: x\r\n\r\n"), 400);
  EXPECT_EQ(status("GET /\xc3\xa9 HTTP/1.1\r\nHost: x\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.1x\r\nHost: x\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / http/1.1\r\nHost: x\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.2\r\nHost: x\r\n\r\n"), 505);
  EXPECT_EQ(status("GET / HTTP/2.0\r\nHost: x\r\n\r\n"), 505);
  EXPECT_EQ(status("BREW / HTTP/1.1\r\nHost: x\r\n\r\n"), 501);
  EXPECT_EQ(status("get / HTTP/1.1\r\nHost: x\r\n\r\n"), 501);  // methods are case-sensitive
  EXPECT_EQ(status("G(T / HTTP/1.1\r\nHost: x\r\n\r\n"), 400);  // not a token
  EXPECT_EQ(status("TRACE / HTTP/1.1\r\nHost: x\r\n\r\n"), 405);
  EXPECT_EQ(status("CONNECT x:443 HTTP/1.1\r\nHost: x\r\n\r\n"), 405);
  EXPECT_EQ(status("GET * HTTP/1.1\r\nHost: x\r\n\r\n"), 400);
  EXPECT_EQ(status("OPTIONS * HTTP/1.1\r\nHost: x\r\n\r\n"), 200);
  EXPECT_EQ(status("GET ftp://x/ HTTP/1.1\r\nHost: x\r\n\r\n"), 400);
  EXPECT_EQ(status("GET http://u@x/ HTTP/1.1\r\nHost: x\r\n\r\n"), 400);
  EXPECT_EQ(status("GET /" + std::string(8192, 'a') + " HTTP/1.1\r\nHost: x\r\n\r\n"), 414);
}

TEST(HttpHead, FieldsAreTokensColonValuesWithoutControls) {
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost: x\r\nX-A: a\r\n b\r\n\r\n"), 400);  // obs-fold
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost: x\r\n: a\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost: x\r\nX A: a\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost: x\r\nX-A : a\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost: x\r\nX-A\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost: x\r\nX-A: a\0b\r\n\r\n"s), 400);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost: x\r\nX-A: a\rb\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost: x\r\nX-A: caf\xc3\xa9\r\n\r\n"), 200);  // obs-text is allowed
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost: x\r\nX-A: " + std::string(8192, 'a') + "\r\n\r\n"), 431);
}

TEST(HttpHead, HostAndTheMessageLengthAreUnambiguous) {
  EXPECT_EQ(status("GET / HTTP/1.1\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.0\r\n\r\n"), 200);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost: a\r\nHost: a\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost: a b\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost: x\r\nContent-Length: 1\r\nContent-Length: 1\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost: x\r\nContent-Length: 1, 1\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost: x\r\nContent-Length: -1\r\n\r\n"), 400);
  EXPECT_EQ(status("GET / HTTP/1.1\r\nHost: x\r\nContent-Length: 99999999999999999999\r\n\r\n"), 400);
  EXPECT_EQ(status("POST / HTTP/1.1\r\nHost: x\r\nContent-Length: 1\r\nTransfer-Encoding: chunked\r\n\r\n"), 400);
  EXPECT_EQ(status("POST / HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked, gzip\r\n\r\n"), 400);
  EXPECT_EQ(status("POST / HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: gzip, chunked\r\n\r\n"), 501);
  EXPECT_EQ(status("POST / HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\nTransfer-Encoding: chunked\r\n\r\n"),
            400);
  EXPECT_EQ(status("POST / HTTP/1.0\r\nTransfer-Encoding: chunked\r\n\r\n"), 400);
}

TEST(HttpHead, WhatIsNoHttpIsRefusedBeforeItsHeadEnds) {
  EXPECT_TRUE(refuse_early("\x16\x03\x01\x02", 0));                // a TLS ClientHello
  EXPECT_TRUE(refuse_early("GET / HTTP/1.1\rHost", 0));            // a CR that ends no line
  EXPECT_TRUE(refuse_early("GET /\0"s, 0));                        // a NUL
  EXPECT_FALSE(refuse_early("GET / HTTP/1.1\r", 0));               // a CR whose LF may follow
  EXPECT_FALSE(refuse_early("GET / HTTP/1.1\r\nHost: x\r\n", 0));  // a head on its way
  EXPECT_EQ(refuse_unfinished(std::string(9000, 'a'))->status, 414);
  EXPECT_EQ(refuse_unfinished("GET / HTTP/1.1\r\nX: " + std::string(60000, 'a'))->status, 431);
  EXPECT_FALSE(refuse_unfinished("GET / HTTP/1.1\r\nX: " + std::string(40000, 'a')));  // may still end
}

}  // namespace
}  // namespace rockd::http
