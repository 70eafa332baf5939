// libFuzzer over the strict request head (rockd/http_head.hpp): any bytes a client may send.
// What must hold for every input:
//   - nothing crashes, hangs or trips a sanitizer;
//   - a refusal has one of the statuses RFC 9112 names for it, and says why;
//   - a head that passes is rewritten into a canonical head that passes again, unchanged, with
//     the same method, target and framing: what httplib reads is a fixed point of the parser,
//     so no reader downstream can see a different request in it (within limits two fields and
//     a target's length above the client's, which the canonical form may add);
//   - the head's end is found the same whether the bytes arrive at once or in two parts.
// Run by scripts/fuzz SECONDS beside rock_fuzz.
#include <cstddef>
#include <cstdint>
#include <string>

#include "rockd/http_head.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rockd::http;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const std::size_t end = head_end(bytes);
  if (size > 0) {  // arriving in two parts: the resumed search agrees
    const std::size_t split = data[0] % size;
    if (head_end(bytes.substr(0, split)) == std::string_view::npos && head_end(bytes, split) != end) __builtin_trap();
  }
  (void)refuse_early(bytes, 0);
  if (end == std::string_view::npos) return 0;
  const auto parsed = parse_head(bytes.substr(0, end));
  if (const auto* r = std::get_if<Refusal>(&parsed)) {
    const int s = r->status;
    if (!(s == 400 || s == 405 || s == 414 || s == 431 || s == 501 || s == 505) || r->detail.empty()) __builtin_trap();
    return 0;
  }
  const Head& head = std::get<Head>(parsed);
  if (head_end(head.canonical) != head.canonical.size()) __builtin_trap();
  // The canonical head may hold two fields more than the client's (Host from an absolute-form
  // target, Connection: close) and a Host line as long as the target: the limits are the client's.
  Limits relaxed;
  relaxed.max_fields += 2;
  relaxed.max_field_bytes += relaxed.max_target + 64;
  relaxed.max_field_line += 16;
  const auto again = parse_head(head.canonical, relaxed);
  const auto* h = std::get_if<Head>(&again);
  if (h == nullptr || h->canonical != head.canonical || h->method != head.method || h->target != head.target ||
      h->keep_alive != head.keep_alive || h->has_body != head.has_body)
    __builtin_trap();
  return 0;
}
