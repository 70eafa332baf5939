// rock/params.hpp — the parameters of a rock, their names, ranges, presets and validation.
//
// One set of names serves the HTTP query (?seed=7&iterations=5), the CLI (--seed 7) and this
// struct (shared/CONTRACT.md). Text comes in as (name, value) pairs and is parsed strictly by
// parse_params(): unknown names, duplicates, malformed numbers, NaN/inf and out-of-range values
// are a ParamError naming the parameter and its allowed range. Ranges are hard limits, never
// clamped. Nothing here allocates more than the input's size or does any generation work.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace rock {

enum class Method { inflate, chip };
enum class Base { tetra, octa, icosa, cube };
enum class Movement { edge, half };
enum class Format { glb, gltf, obj };
enum class Normals { smooth, flat, mix };
enum class Material { granite, gem };
enum class Tessellation { delaunay, subdivide, earclip, sharpest };  // method=chip face tessellation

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

// Every parameter of a rock after the preset and the defaults are applied.
struct Params {
  std::uint64_t seed = 0;
  Method method = Method::inflate;
  Base base = Base::icosa;
  int iterations = 4;     // 0 … 8
  int phase1 = 4;         // 0 … iterations: steps of full growth, the rest grow half as much
  Movement movement = Movement::edge;
  double k = 0.2;         // 0 … 1, edge-length fraction for movement=edge
  bool smoothing = true;  // movement × 1/step
  Interval growth{0.5, 1.0};        // random factor R, within 0 … 2
  Interval squash_y{0.333, 0.667};  // random y scale of base vertices, within 0.05 … 1
  Interval squash_z{0.5, 1.0};      // random z scale of base vertices, within 0.05 … 1
  double roughness = 0;   // 0 … 0.25, fBm displacement as a fraction of the size
  double size = 1;        // 0.01 … 1000 metres, the longest extent
  Format format = Format::glb;
  Normals normals = Normals::smooth;
  double mix = 0.5;       // 0 … 1, flat↔phong for normals=mix
  Material material = Material::granite;  // exported PBR material: rough grey granite or glossy gem

  // method=chip (thesis 3.3): a box of relative dimensions, segmented edges, corner chipping.
  Vec3d box{1.0, 0.75, 0.55};     // each 0.1 … 1, scaled so the longest is 1
  double unit = 0.08;             // 0.02 … 0.5: S_unit, the segment length, relative to the box
  double jitter = 0.2;            // 0 … 0.5: random shift of segment points, a fraction of S_unit
  int chips = 3;                  // 0 … 8 corners chipped per round
  int rounds = 1;                 // 0 … 6 rounds, each on the corners the last one made
  double chip_depth = 0.25;       // 0.05 … 0.45: fraction of each feature edge cut away
  double chip_variation = 0.3;    // 0 … 0.9: random relative variation of the depth per edge
  Tessellation tessellation = Tessellation::delaunay;

  bool operator==(const Params&) const = default;
};

// What was wrong with the input: the parameter's name and a sentence saying why and what is allowed.
struct ParamError {
  std::string param;
  std::string detail;
};

// Either a value or a ParamError (std::expected arrives with C++23).
template <class T>
class Expected {
 public:
  Expected(T value) : v_(std::move(value)) {}
  Expected(ParamError error) : v_(std::move(error)) {}
  explicit operator bool() const { return v_.index() == 0; }
  const T& value() const { return std::get<0>(v_); }
  T& value() { return std::get<0>(v_); }
  const ParamError& error() const { return std::get<1>(v_); }

 private:
  std::variant<T, ParamError> v_;
};

// A parameter as users see it: for --help, the OpenAPI check and error messages.
struct ParamSpec {
  std::string_view name;
  std::string_view type;          // "integer", "number", "boolean", "enum", "interval"
  std::string_view range;         // human-readable allowed values, e.g. "0 … 8"
  std::string_view default_text;  // e.g. "4", "0.5,1", "iterations"
  std::string_view help;
};

// Every parameter parse_params() accepts, in canonical order.
std::span<const ParamSpec> param_specs();

// Presets: names and the parameters they set (as name=value text, parsed like user input).
struct Preset {
  std::string_view name;
  std::string_view settings;  // e.g. "base=icosa movement=edge iterations=3"
  std::string_view help;
};
std::span<const Preset> presets();

using RawParam = std::pair<std::string, std::string>;

// Parses user input into Params: defaults, then the preset named by `preset` (if any), then the
// explicit values, which win. Unknown names and duplicates are errors. Fails on the first bad
// parameter, in input order.
Expected<Params> parse_params(std::span<const RawParam> raw);

// Checks cross-field constraints and ranges of an already-built Params (parse_params calls it).
std::optional<ParamError> validate(const Params& params);

// Triangles the parameters produce, computed without generating: exact for method=inflate, an
// upper estimate for method=chip (from the box's area and S_unit).
std::uint64_t triangle_count(const Params& params);

std::string_view to_string(Method);
std::string_view to_string(Base);
std::string_view to_string(Movement);
std::string_view to_string(Format);
std::string_view to_string(Normals);
std::string_view to_string(Material);
std::string_view to_string(Tessellation);

// File extension and MIME type of a body format.
std::string_view file_extension(Format);
std::string_view mime_type(Format);

}  // namespace rock
