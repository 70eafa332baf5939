// rock/schema.hpp — how a parameter is described: one row per parameter, and nothing else.
//
// A parameter table (rock::param_fields() for meshes, rock::render::preview_fields() for
// previews) is the only description of its parameters there is. Everything that needs to know
// a parameter reads its row: strict parsing of query and CLI text, validate(), rockgen --help,
// the canonical key, the typed `params` of /rock.json, GET /params.json, and the README and
// OpenAPI tables generated from /params.json (scripts/schema-docs). Adding a parameter is one
// row, its use, and its tests.
//
// A row is plain metadata (ParamInfo) plus two accessors that move a ParamValue in and out of
// the struct the parameters live in. The accessors are made from a pointer to member, so a row
// names its field once: `integer<&Params::iterations>("iterations", 0, 8, "…")`.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

namespace rock {

enum class ParamType { integer, number, pair, triple, enumeration, boolean, color };
std::string_view to_string(ParamType type);

// The methods a parameter belongs to: it takes effect, and enters the key, only under them.
enum class Applies { all, inflate, chip };
std::string_view to_string(Applies applies);

// A closed interval [lo, hi] of a random draw (growth, squash_y, squash_z).
struct Interval {
  double lo = 0;
  double hi = 0;
  bool operator==(const Interval&) const = default;
};

struct Vec3d {
  double x = 0, y = 0, z = 0;
  bool operator==(const Vec3d&) const = default;
};

// An RGBA colour, each channel 0 … 1 (stored as n/255, so it prints back exactly).
struct Rgba {
  float r = 0, g = 0, b = 0, a = 1;
  bool operator==(const Rgba&) const = default;
};

// One parameter's value in a form that fits every type.
struct ParamValue {
  std::uint64_t integer = 0;  // integer
  double numbers[4] = {};     // number [0]; pair [0, 1]; triple [0, 1, 2]; color r, g, b, a
  int index = 0;              // enumeration: index into values; boolean: 0 or 1
};

// "Only when `param` is `value`" (k only under movement=edge), or with `negated` "only when it is
// not" (hurst unless relief=0): otherwise the parameter has no effect and stays out of the key.
struct Condition {
  std::string_view param;
  std::string_view value;
  bool negated = false;
  // Whether a parameter whose value prints as `text` meets the condition.
  constexpr bool met_by(std::string_view text) const { return (text == value) != negated; }
};

// What a row says about its parameter, independent of where the value is stored.
struct ParamInfo {
  std::string_view name;
  ParamType type = ParamType::number;
  std::string_view help;
  double lo = 0, hi = 0;                     // number, pair, triple: every element lies in lo … hi
  std::uint64_t min = 0, max = 0;            // integer
  std::span<const std::string_view> values;  // enumeration, in the order of the C++ enum
  // integer: the upper limit is this other parameter (phase1 ≤ iterations), which is also its
  // default; a preset's value shrinks with a smaller explicit bound, the user's own never does.
  std::string_view bound;
  Applies applies = Applies::all;
  Condition only_when;
  bool in_key = true;  // false: cannot change the bytes (format) or is an input only (preset)
  bool stored = true;  // false: input only, no field of its own (preset)
};

// A row of the table for the parameter struct S.
template <class S>
struct ParamField : ParamInfo {
  ParamValue (*get)(const S&) = nullptr;
  void (*set)(S&, const ParamValue&) = nullptr;

  constexpr ParamField only_for(Applies a) const {
    auto f = *this;
    f.applies = a;
    return f;
  }
  constexpr ParamField when(std::string_view param, std::string_view value) const {
    auto f = *this;
    f.only_when = {param, value};
    return f;
  }
  constexpr ParamField unless(std::string_view param, std::string_view value) const {
    auto f = *this;
    f.only_when = {param, value, true};
    return f;
  }
  constexpr ParamField not_in_key() const {
    auto f = *this;
    f.in_key = false;
    return f;
  }
  constexpr ParamField bounded_by(std::string_view param) const {
    auto f = *this;
    f.bound = param;
    return f;
  }
};

// Strict parsing of one value: the exact grammar of its type (std::from_chars, finite,
// nothing trailing) and its range. nullopt when the text is not a valid value. A bound is not
// checked here (it needs the other parameter): validate() does that.
std::optional<ParamValue> parse_value(const ParamInfo& info, std::string_view text);

// Whether a value lies in the row's range (enums: a known index). A bound is not checked.
bool in_range(const ParamInfo& info, const ParamValue& value);

// The canonical text of a value: shortest round-trip numbers, enum names, "true"/"false",
// "lo,hi", "x,y,z", colours as 6 (opaque) or 8 lowercase hex digits, or "transparent".
std::string format_value(const ParamInfo& info, const ParamValue& value);

// The allowed values for --help and errors: "0 … 8", "lo,hi within 0 … 2", "tetra|octa|…".
std::string range_text(const ParamInfo& info);

// "iterations must be an integer in 0 … 8, got '12'".
std::string value_error(const ParamInfo& info, std::string_view got);

// How to move a C++ field in and out of a ParamValue; overloaded for each stored type.
inline ParamValue to_value(std::uint64_t v) {
  ParamValue p;
  p.integer = v;
  return p;
}
inline ParamValue to_value(int v) {
  ParamValue p;
  p.integer = static_cast<std::uint64_t>(v);
  return p;
}
inline ParamValue to_value(double v) {
  ParamValue p;
  p.numbers[0] = v;
  return p;
}
inline ParamValue to_value(bool v) {
  ParamValue p;
  p.index = v ? 1 : 0;
  return p;
}
inline ParamValue to_value(Interval v) {
  ParamValue p;
  p.numbers[0] = v.lo;
  p.numbers[1] = v.hi;
  return p;
}
inline ParamValue to_value(Vec3d v) {
  ParamValue p;
  p.numbers[0] = v.x;
  p.numbers[1] = v.y;
  p.numbers[2] = v.z;
  return p;
}
inline ParamValue to_value(Rgba v) {
  ParamValue p;
  p.numbers[0] = v.r;
  p.numbers[1] = v.g;
  p.numbers[2] = v.b;
  p.numbers[3] = v.a;
  return p;
}
template <class E, class = std::enable_if_t<std::is_enum_v<E>>>
ParamValue to_value(E v) {
  ParamValue p;
  p.index = static_cast<int>(v);
  return p;
}

inline void from_value(const ParamValue& p, std::uint64_t& v) { v = p.integer; }
inline void from_value(const ParamValue& p, int& v) { v = static_cast<int>(p.integer); }
inline void from_value(const ParamValue& p, double& v) { v = p.numbers[0]; }
inline void from_value(const ParamValue& p, bool& v) { v = p.index != 0; }
inline void from_value(const ParamValue& p, Interval& v) { v = {p.numbers[0], p.numbers[1]}; }
inline void from_value(const ParamValue& p, Vec3d& v) { v = {p.numbers[0], p.numbers[1], p.numbers[2]}; }
inline void from_value(const ParamValue& p, Rgba& v) {
  v = {static_cast<float>(p.numbers[0]), static_cast<float>(p.numbers[1]), static_cast<float>(p.numbers[2]),
       static_cast<float>(p.numbers[3])};
}
template <class E, class = std::enable_if_t<std::is_enum_v<E>>>
void from_value(const ParamValue& p, E& v) {
  v = static_cast<E>(p.index);
}

namespace schema_detail {
template <auto Member>
struct MemberOf;
template <class S, class T, T S::*Member>
struct MemberOf<Member> {
  using Struct = S;
  static ParamValue get(const S& s) { return to_value(s.*Member); }
  static void set(S& s, const ParamValue& v) { from_value(v, s.*Member); }
};
template <auto Member>
using StructOf = typename MemberOf<Member>::Struct;

template <auto Member>
constexpr ParamField<StructOf<Member>> row(ParamInfo info) {
  ParamField<StructOf<Member>> f;
  static_cast<ParamInfo&>(f) = info;
  f.get = &MemberOf<Member>::get;
  f.set = &MemberOf<Member>::set;
  return f;
}
}  // namespace schema_detail

// The rows, one builder per type.
constexpr ParamInfo info(std::string_view name, ParamType type, std::string_view help) {
  ParamInfo i;
  i.name = name;
  i.type = type;
  i.help = help;
  return i;
}
template <auto Member>
constexpr auto integer(std::string_view name, std::uint64_t min, std::uint64_t max, std::string_view help) {
  ParamInfo i = info(name, ParamType::integer, help);
  i.min = min;
  i.max = max;
  return schema_detail::row<Member>(i);
}
// number, pair, triple: every element lies in lo … hi.
template <auto Member>
constexpr auto ranged(std::string_view name, ParamType type, double lo, double hi, std::string_view help) {
  ParamInfo i = info(name, type, help);
  i.lo = lo;
  i.hi = hi;
  return schema_detail::row<Member>(i);
}
template <auto Member>
constexpr auto number(std::string_view name, double lo, double hi, std::string_view help) {
  return ranged<Member>(name, ParamType::number, lo, hi, help);
}
template <auto Member>
constexpr auto pair(std::string_view name, double lo, double hi, std::string_view help) {
  return ranged<Member>(name, ParamType::pair, lo, hi, help);
}
template <auto Member>
constexpr auto triple(std::string_view name, double lo, double hi, std::string_view help) {
  return ranged<Member>(name, ParamType::triple, lo, hi, help);
}
template <auto Member>
constexpr auto enumeration(std::string_view name, std::span<const std::string_view> values, std::string_view help) {
  ParamInfo i = info(name, ParamType::enumeration, help);
  i.values = values;
  return schema_detail::row<Member>(i);
}
template <auto Member>
constexpr auto boolean(std::string_view name, std::string_view help) {
  return schema_detail::row<Member>(info(name, ParamType::boolean, help));
}
template <auto Member>
constexpr auto color(std::string_view name, std::string_view help) {
  return schema_detail::row<Member>(info(name, ParamType::color, help));
}
// A parameter that is input only: it has values but no field (preset).
template <class S>
constexpr ParamField<S> input_only(std::string_view name, std::span<const std::string_view> values,
                                   std::string_view help) {
  ParamField<S> f;
  static_cast<ParamInfo&>(f) = info(name, ParamType::enumeration, help);
  f.values = values;
  f.in_key = false;
  f.stored = false;
  return f;
}

// The row of `name` in a table, or nullptr.
template <class S>
const ParamField<S>* find_field(std::span<const ParamField<S>> table, std::string_view name) {
  for (const auto& f : table)
    if (f.name == name) return &f;
  return nullptr;
}

// The default text of a row: its value in a default-constructed S, the bound's name, or "none".
template <class S>
std::string default_text(const ParamField<S>& f) {
  if (!f.bound.empty()) return std::string(f.bound);
  if (!f.stored) return "none";
  return format_value(f, f.get(S{}));
}

}  // namespace rock
