// rockd/http_head.hpp — the request head as RFC 9112 frames it, checked before cpp-httplib reads
// a byte of it.
//
// A byte a client sent must never be taken for another request: that is how a shared cache is
// poisoned (a body parsed as the next request on a kept-alive upstream connection, answered, and
// cached under the victim's URL). httplib's own parser is lenient where framing must be strict
// (duplicate Content-Length, "Transfer-Encoding :", obs-fold, bare CR, missing Host), so the gate
// parses every complete head here first and gives httplib only a head that passed, rewritten in
// one canonical form: CRLF lines, an origin-form target, trimmed values, and without the fields
// rockd does not honour (Range, If-Range, Expect). A head that fails is answered by the gate with
// the status RFC 9112 names, and its connection is closed.
//
// rockd takes no request bodies. A request that announces one (Content-Length > 0, or chunked) is
// still answered (405, 400, 204 …), but never keeps its connection: the body is not read, so no
// byte of it can be read as a request.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

namespace rockd::http {

struct Limits {
  std::size_t max_target = 8192;            // request-target bytes; longer is 414
  std::size_t max_field_line = 8192;        // one field line with its CRLF; longer is 431
  std::size_t max_fields = 100;             // field lines; more is 431
  std::size_t max_field_bytes = 32 * 1024;  // name + value + 4 over all fields; more is 431
  std::size_t max_head = 48 * 1024;         // a whole head; a longer one that has not ended is 431
};

// A head that cannot be served: the status to answer and a sentence saying why. The connection
// closes after the answer, whatever the status.
struct Refusal {
  int status;  // 400, 405 (TRACE, CONNECT), 414, 431, 501, 505
  std::string detail;
};

struct Head {
  std::string method;
  std::string target;      // origin-form ("/rock?seed=1"), or "*" for OPTIONS
  bool keep_alive = true;  // the connection may serve another request after this one
  bool has_body = false;   // a body was announced (never read: the connection closes after)
  std::string canonical;   // the head httplib reads, blank line included
};

// Just past the blank line that ends a head starting at bytes[0], or npos while it has not all
// arrived. Lines end in LF; a CR before it is part of the line end (RFC 9112 §2.2). `from` is
// where an earlier call stopped looking, so that a head arriving byte by byte is scanned once.
std::size_t head_end(std::string_view bytes, std::size_t from = 0);

// The empty lines a client may send before a request line (RFC 9112 §2.2: ignored).
std::size_t leading_empty_lines(std::string_view bytes);

// What bytes [from, size) of a head still arriving already show: not an HTTP/1.x request (a TLS
// ClientHello, binary), a NUL, or a CR that does not end a line. nginx answers these at once
// instead of waiting for a blank line that may never come.
std::optional<Refusal> refuse_early(std::string_view bytes, std::size_t from);

// What a head still arriving is refused with once it is too long to be one: 414 as soon as its
// request line has passed the target limit without ending, 431 past `max_head`; nullopt while
// it may still end in time.
std::optional<Refusal> refuse_unfinished(std::string_view bytes, const Limits& limits = {});

// Parses and checks a complete head, as head_end() delimits it.
std::variant<Head, Refusal> parse_head(std::string_view head, const Limits& limits = {});

}  // namespace rockd::http
