// The strict request head: RFC 9112 §2–§7 and RFC 9110 §5 as a recipient must apply them.
#include "rockd/http_head.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>

namespace rockd::http {
namespace {

// tchar (RFC 9110 §5.6.2): the bytes of a method and of a field name.
constexpr std::array<bool, 256> make_tchar() {
  std::array<bool, 256> t{};
  for (int c = '0'; c <= '9'; ++c) t[c] = true;
  for (int c = 'A'; c <= 'Z'; ++c) t[c] = t[c + 32] = true;
  for (char c : std::string_view("!#$%&'*+-.^_`|~")) t[static_cast<unsigned char>(c)] = true;
  return t;
}
constexpr auto kTchar = make_tchar();

bool is_token(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return kTchar[static_cast<unsigned char>(c)]; });
}

// field-vchar / SP / HTAB (RFC 9110 §5.5): no NUL, CR, LF, other controls or DEL.
bool is_field_value(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return c == '\t' || (c >= 0x20 && c != 0x7f);
  });
}

// A request-target is visible ASCII only (RFC 3986 has no spaces, controls or bytes above 0x7E).
bool is_target(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return c > 0x20 && c < 0x7f;
  });
}

// uri-host [ ":" port ] (RFC 3986 reg-name / IP-literal / IPv4address): what a Host value may hold.
bool is_authority(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return std::isalnum(c) || std::string_view("-._~!$&'()*+,;=:[]%").find(ch) != std::string_view::npos;
  });
}

char lower(char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c + 32) : c; }

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) { return lower(x) == lower(y); });
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// Calls f(element) for each element of a #list (RFC 9110 §5.6.1), empty ones skipped.
template <class F>
void for_each_element(std::string_view list, F&& f) {
  while (!list.empty()) {
    const std::size_t comma = list.find(',');
    const std::string_view e = trim(list.substr(0, comma));
    if (!e.empty()) f(e);
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
  }
}

Refusal bad(std::string detail) { return {400, std::move(detail)}; }

constexpr std::string_view kKnownMethods[] = {"GET",     "HEAD",  "POST",    "PUT",  "DELETE",
                                              "OPTIONS", "PATCH", "CONNECT", "TRACE"};

}  // namespace

std::size_t head_end(std::string_view bytes, std::size_t from) {
  // The head ends at LF, optional CR, LF: "\n\n" or "\n\r\n".
  for (std::size_t at = bytes.find('\n', from > 2 ? from - 2 : 0); at != std::string_view::npos;
       at = bytes.find('\n', at + 1)) {
    if (at + 1 < bytes.size() && bytes[at + 1] == '\n') return at + 2;
    if (at + 2 < bytes.size() && bytes[at + 1] == '\r' && bytes[at + 2] == '\n') return at + 3;
  }
  return std::string_view::npos;
}

std::size_t leading_empty_lines(std::string_view bytes) {
  std::size_t at = 0;
  for (;;) {
    if (at < bytes.size() && bytes[at] == '\n')
      at += 1;
    else if (at + 1 < bytes.size() && bytes[at] == '\r' && bytes[at + 1] == '\n')
      at += 2;
    else
      return at;
  }
}

std::optional<Refusal> refuse_early(std::string_view bytes, std::size_t from) {
  if (from == 0 && !bytes.empty() && !kTchar[static_cast<unsigned char>(bytes[0])])
    return bad("not an HTTP/1.x request (rockd speaks HTTP/1.1 without TLS)");
  for (std::size_t i = from; i < bytes.size(); ++i) {
    if (bytes[i] == '\0') return bad("the request head holds a NUL byte");
    if (bytes[i] == '\r' && i + 1 < bytes.size() && bytes[i + 1] != '\n')
      return bad("the request head holds a CR that does not end a line");
  }
  return std::nullopt;
}

std::optional<Refusal> refuse_unfinished(std::string_view bytes, const Limits& limits) {
  // The request line's own slack beyond the target: method, two spaces and the version.
  const std::size_t line = bytes.find('\n'), longest_line = limits.max_target + 32;
  if (line == std::string_view::npos ? bytes.size() > longest_line : line > longest_line)
    return Refusal{414, "the request target is longer than " + std::to_string(limits.max_target) + " bytes"};
  if (bytes.size() > limits.max_head)
    return Refusal{431, "the request head is larger than " + std::to_string(limits.max_head / 1024) + " KiB"};
  return std::nullopt;
}

namespace {

// The head's lines, each without its LF and an optional CR before it (RFC 9112 §2.2).
class Lines {
 public:
  explicit Lines(std::string_view head) : head_(head) {}
  // The next line, or nullopt when it holds a CR that ends no line (a bare CR).
  std::optional<std::string_view> next() {
    const std::size_t lf = head_.find('\n', at_);
    std::string_view line = head_.substr(at_, (lf == std::string_view::npos ? head_.size() : lf) - at_);
    at_ = lf == std::string_view::npos ? head_.size() : lf + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find('\r') != std::string_view::npos) return std::nullopt;
    return line;
  }
  std::size_t consumed() const { return at_; }
  bool done() const { return at_ == head_.size(); }

 private:
  std::string_view head_;
  std::size_t at_ = 0;
};

struct RequestLine {
  std::string_view method, target, version;
};

// request-line = method SP request-target SP HTTP-version (§3), single spaces, nothing else.
std::variant<RequestLine, Refusal> parse_request_line(std::string_view line, const Limits& limits) {
  const std::size_t sp1 = line.find(' ');
  const std::size_t sp2 = sp1 == std::string_view::npos ? sp1 : line.find(' ', sp1 + 1);
  if (sp2 == std::string_view::npos || line.find(' ', sp2 + 1) != std::string_view::npos)
    return bad("the request line is not METHOD SP TARGET SP HTTP-VERSION");
  const RequestLine r{line.substr(0, sp1), line.substr(sp1 + 1, sp2 - sp1 - 1), line.substr(sp2 + 1)};
  if (!is_token(r.method)) return bad("the method is not a token");
  if (r.target.size() > limits.max_target)
    return Refusal{414, "the request target is longer than " + std::to_string(limits.max_target) + " bytes"};
  if (r.target.empty() || !is_target(r.target))
    return bad("the request target holds a space, a control or a non-ASCII byte");
  const std::string_view v = r.version;
  if (v.size() != 8 || !v.starts_with("HTTP/") || !std::isdigit(static_cast<unsigned char>(v[5])) || v[6] != '.' ||
      !std::isdigit(static_cast<unsigned char>(v[7])))
    return bad("the request line does not end in HTTP/1.1 or HTTP/1.0");
  if (v != "HTTP/1.1" && v != "HTTP/1.0")
    return Refusal{505, std::string(v) + " is not served; rockd speaks HTTP/1.1 and HTTP/1.0"};
  if (std::find(std::begin(kKnownMethods), std::end(kKnownMethods), r.method) == std::end(kKnownMethods))
    return Refusal{501, "the method " + std::string(r.method.substr(0, 32)) + " is not implemented; use GET or HEAD"};
  if (r.method == "TRACE" || r.method == "CONNECT")
    return Refusal{405, std::string(r.method) + " is not allowed; use GET or HEAD"};
  return r;
}

// The request-target's forms (§3.2): origin-form; absolute-form, reduced to origin-form with its
// authority taking Host's place; asterisk-form for OPTIONS only.
struct Target {
  std::string origin_form;
  std::string_view authority;  // non-empty for an absolute-form target
};

std::variant<Target, Refusal> parse_target(std::string_view method, std::string_view target) {
  if (target[0] == '/') return Target{std::string(target), {}};
  if (target == "*") {
    if (method != "OPTIONS") return bad("the target * is only for OPTIONS");
    return Target{std::string(target), {}};
  }
  const std::size_t scheme_end = target.find("://");
  const std::string_view scheme = target.substr(0, scheme_end);
  if (scheme_end == std::string_view::npos || !(iequals(scheme, "http") || iequals(scheme, "https")))
    return bad("the request target is neither a path nor an http URI");
  const std::string_view rest = target.substr(scheme_end + 3);
  const std::size_t path = rest.find_first_of("/?");
  const std::string_view authority = rest.substr(0, path);
  if (authority.empty() || authority.find('@') != std::string_view::npos || !is_authority(authority))
    return bad("the request target's authority is not a host");
  if (path == std::string_view::npos) return Target{"/", authority};
  return Target{rest[path] == '?' ? "/" + std::string(rest.substr(path)) : std::string(rest.substr(path)), authority};
}

// What the fields say about framing, and the ones httplib is given (restated, trimmed).
struct Fields {
  std::string kept;  // "Name: value\r\n" lines
  std::size_t hosts = 0, lengths = 0, encodings = 0;
  bool chunked = false, close = false, keep_alive_token = false;
  std::uint64_t content_length = 0;
};

// One field line's framing meaning (Host, Content-Length, Transfer-Encoding, Connection) added
// to `f`; whether httplib is given it as it is.
std::optional<Refusal> interpret_field(std::string_view name, std::string_view value, bool absolute, Fields& f,
                                       bool& keep) {
  keep = true;
  if (iequals(name, "host")) {
    if (++f.hosts > 1) return bad("the request has more than one Host field");
    if (!is_authority(value)) return bad("the Host field is not a host");
    keep = !absolute;
  } else if (iequals(name, "content-length")) {
    if (++f.lengths > 1) return bad("the request has more than one Content-Length field");
    if (value.empty() || value.size() > 18 ||
        !std::all_of(value.begin(), value.end(), [](char c) { return c >= '0' && c <= '9'; }))
      return bad("Content-Length is not a number");
    for (char c : value) f.content_length = f.content_length * 10 + static_cast<std::uint64_t>(c - '0');
    // Restated as the number it is ("00" is 0), so that every reader downstream agrees.
    f.kept.append(name).append(": ").append(std::to_string(f.content_length)).append("\r\n");
    keep = false;
  } else if (iequals(name, "transfer-encoding")) {
    if (++f.encodings > 1) return bad("the request has more than one Transfer-Encoding field");
    std::string_view last;
    std::size_t codings = 0;
    for_each_element(value, [&](std::string_view e) {
      last = e;
      ++codings;
    });
    // The message's length is unknown unless chunked comes last (§6.3): that is a framing error.
    if (!iequals(last, "chunked")) return bad("Transfer-Encoding does not end in chunked");
    if (codings > 1) return Refusal{501, "transfer codings other than chunked are not implemented"};
    f.chunked = true;
  } else if (iequals(name, "connection")) {
    for_each_element(value, [&](std::string_view e) {
      if (iequals(e, "close")) f.close = true;
      if (iequals(e, "keep-alive")) f.keep_alive_token = true;
    });
    keep = false;  // restated from keep_alive
  } else if (iequals(name, "range") || iequals(name, "if-range") || iequals(name, "expect")) {
    // Every answer is the whole representation: rockd honours no range (a cache must never
    // store part of a body under the whole one's ETag), and needs no 100-continue for a body
    // it never reads.
    keep = false;
  }
  return std::nullopt;
}

// field-line = field-name ":" OWS field-value OWS (§5), up to the blank line.
std::variant<Fields, Refusal> parse_fields(Lines& lines, bool absolute, const Limits& limits) {
  Fields f;
  std::size_t count = 0, bytes = 0;
  for (;;) {
    const std::size_t line_start = lines.consumed();
    const auto field = lines.next();
    if (!field) return bad("a header field holds a CR that does not end its line");
    if (field->empty()) return f;
    if (lines.consumed() - line_start > limits.max_field_line)
      return Refusal{431, "a request header line is longer than " + std::to_string(limits.max_field_line) + " bytes"};
    if ((*field)[0] == ' ' || (*field)[0] == '\t') return bad("obsolete line folding is not accepted (RFC 9112 §5.2)");
    const std::size_t colon = field->find(':');
    if (colon == std::string_view::npos) return bad("a header line has no colon");
    const std::string_view name = field->substr(0, colon), value = trim(field->substr(colon + 1));
    if (!is_token(name)) return bad("a header field name is empty or holds a space or a separator");
    if (!is_field_value(value)) return bad("the header field " + std::string(name) + " holds a control byte");
    bytes += name.size() + value.size() + 4;
    if (++count > limits.max_fields || bytes > limits.max_field_bytes)
      return Refusal{431, "the request has more than " + std::to_string(limits.max_fields) + " header fields or " +
                              std::to_string(limits.max_field_bytes) + " bytes of them"};
    bool keep = true;
    if (auto refusal = interpret_field(name, value, absolute, f, keep)) return *refusal;
    if (keep) f.kept.append(name).append(": ").append(value).append("\r\n");
  }
}

}  // namespace

std::variant<Head, Refusal> parse_head(std::string_view head, const Limits& limits) {
  Lines lines(head);
  const auto first = lines.next();
  if (!first) return bad("the request line holds a CR that does not end it");
  auto line = parse_request_line(*first, limits);
  if (auto* r = std::get_if<Refusal>(&line)) return std::move(*r);
  const RequestLine& rl = std::get<RequestLine>(line);
  auto target = parse_target(rl.method, rl.target);
  if (auto* r = std::get_if<Refusal>(&target)) return std::move(*r);
  const Target& t = std::get<Target>(target);
  const bool absolute = !t.authority.empty(), http10 = rl.version == "HTTP/1.0";
  auto fields = parse_fields(lines, absolute, limits);
  if (auto* r = std::get_if<Refusal>(&fields)) return std::move(*r);
  const Fields& f = std::get<Fields>(fields);

  if (!lines.done()) return bad("the request head continues after its blank line");
  if (f.hosts == 0 && !http10) return bad("an HTTP/1.1 request needs a Host field (RFC 9112 §3.2)");
  if (f.chunked && f.lengths > 0) return bad("the request has both Content-Length and Transfer-Encoding");
  if (f.chunked && http10) return bad("Transfer-Encoding in an HTTP/1.0 request");

  Head out;
  out.method = rl.method;
  out.target = t.origin_form;
  out.has_body = f.chunked || f.content_length > 0;
  out.keep_alive = !f.close && (!http10 || f.keep_alive_token) && !out.has_body;
  out.canonical.append(rl.method).append(" ").append(out.target).append(" ").append(rl.version).append("\r\n");
  if (absolute) out.canonical.append("Host: ").append(t.authority).append("\r\n");
  out.canonical += f.kept;
  // httplib decides keep-alive from this field alone, and only from these exact spellings.
  if (!out.keep_alive)
    out.canonical += "Connection: close\r\n";
  else if (http10)
    out.canonical += "Connection: Keep-Alive\r\n";
  out.canonical += "\r\n";
  return out;
}

}  // namespace rockd::http
