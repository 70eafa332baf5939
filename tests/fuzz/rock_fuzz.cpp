// libFuzzer over everything a request's query meets before rockd answers: the strict query
// parser, parameter parsing and validation, and, where the parameters are valid and the rock is
// small, generation and its encoder. What must hold for every input:
//   - nothing crashes, hangs or trips a sanitizer (the build adds ASan and UBSan);
//   - an error names a parameter or says what is wrong (never an empty detail);
//   - valid parameters give a rock whose canonical fields parse back to the same key;
//   - the same parameters give the same bytes twice (determinism).
// Run by scripts/fuzz SECONDS (and for a short fixed time by scripts/test).
#include <cstddef>
#include <cstdint>
#include <string>

#include "rock/canonical_key.hpp"
#include "rock/export.hpp"
#include "rock/generate.hpp"
#include "rock/params.hpp"
#include "rockd/query.hpp"

namespace {
// Generation is fast, but the fuzzer wants thousands of inputs a second: small rocks only.
constexpr std::uint64_t kMaxTriangles = 2000;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string target = "/rock?" + std::string(reinterpret_cast<const char*>(data), size);
  const auto raw = rockd::parse_query(target);
  if (!raw) {
    if (raw.error().detail.empty()) __builtin_trap();
    return 0;
  }
  const auto parsed = rock::parse_params(raw.value());
  if (!parsed) {
    if (parsed.error().detail.empty()) __builtin_trap();
    return 0;
  }
  const rock::Params& params = parsed.value();
  const rock::CanonicalKey key = rock::canonical_key(params);
  // The canonical form is itself a valid query for the same rock.
  const auto fields = rock::canonical_fields(params);
  const std::vector<rock::RawParam> again(fields.begin(), fields.end());
  const auto reparsed = rock::parse_params(again);
  if (!reparsed || rock::canonical_key(reparsed.value()).hex() != key.hex()) __builtin_trap();

  if (rock::triangle_count(params) > kMaxTriangles) return 0;
  const rock::Mesh mesh = rock::generate(params);
  const std::string bytes = rock::encode_rock(mesh, params);
  if (bytes.empty()) __builtin_trap();
  if (rock::encode_rock(rock::generate(params), params) != bytes) __builtin_trap();
  return 0;
}
