// rock/params.hpp — the parameters of a rock: the struct, its schema table, presets, parsing.
//
// One set of names serves the HTTP query (?seed=7&iterations=5), the CLI (--seed 7) and this
// struct. param_fields() is the one table that describes them (rock/schema.hpp); GET
// /params.json publishes it and api/openapi.yaml and the README are generated from it. Text
// comes in as (name, value) pairs and is parsed strictly by parse_params(): unknown names,
// duplicates, malformed numbers, NaN/inf and out-of-range values are a ParamError naming the
// parameter and its allowed range. Ranges are hard limits, never clamped. Nothing here
// allocates more than the input's size or does any generation work.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "rock/schema.hpp"

namespace rock {

enum class Method { inflate, chip };
enum class Base { tetra, octa, icosa, cube };
enum class Movement { edge, half };
enum class Format { glb, gltf, obj };
enum class Normals { smooth, flat, mix };
enum class Material { granite, basalt, sandstone, limestone, gem };
enum class Shape { any, equant, disc, rod, blade };  // Zingg's classes (rock/shape.hpp); any: unsteered
enum class ColliderKind { none, hull, box };         // rock/collider.hpp
enum class Compress { none, quantize, meshopt };
// The glTF node layout (rock/export.hpp): the glTF and OMI standards, or Godot 3's import hints.
enum class Layout { gltf, godot3 };
// Baked maps (rock/uv_atlas.hpp); names "0" "256" …
enum class TextureSize { none, s256, s512, s1024, s2048 };
enum class Pose { lying, standing };                                 // the longest axis horizontal (x) or vertical (y)
enum class Tessellation { delaunay, subdivide, earclip, sharpest };  // method=chip face tessellation

// Every parameter of a rock after the preset and the defaults are applied. The initialisers
// are the defaults; names, ranges, help and key rules are the rows of param_fields().
struct Params {
  std::uint64_t seed = 0;
  Method method = Method::inflate;
  Shape shape = Shape::any;
  Base base = Base::icosa;
  int iterations = 4;
  int phase1 = 4;  // default: follows iterations
  Movement movement = Movement::edge;
  double k = 0.2;
  bool smoothing = true;
  Interval growth{0.5, 1.0};
  Interval squash_y{0.333, 0.667};
  Interval squash_z{0.5, 1.0};
  double roughness = 0;
  // The detail stage (rock/detail.hpp), after either method.
  double relief = 0;  // about the RMS of the self-affine field, a fraction of the size
  double hurst = 0.8;
  double facets = 0;
  double cracks = 0;
  double bedding = 0;
  double weathering = 0;
  double conchoidal = 0;  // method=chip: shell-like scoops with ripples in the fracture faces
  Pose pose = Pose::lying;
  double size = 1;
  Format format = Format::glb;
  Normals normals = Normals::smooth;
  double crease = 180;  // degrees: off unless asked (presets ask where rocks have fracture-like edges)
  double mix = 0.5;
  Material material = Material::granite;
  double density = 2700;  // kg/m³: granite
  int lod = 0;            // level of detail: ½^lod of the triangles (rock/lod.hpp)
  bool lods = false;      // glTF: the coarser levels too, as MSFT_lod nodes
  ColliderKind collider = ColliderKind::none;
  Compress compress = Compress::none;
  Layout layout = Layout::gltf;
  TextureSize textures = TextureSize::none;  // glTF: UV atlas and baked PBR maps of this many pixels
  int hull_vertices = 64;

  // method=chip (thesis 3.3): a box of relative dimensions, segmented edges, corner chipping.
  Vec3d box{1.0, 0.55, 0.75};  // lying flat: the short side up
  double box_variation = 0.15;
  double unit = 0.08;
  double jitter = 0.2;
  int chips = 3;
  int rounds = 1;
  double chip_depth = 0.25;
  double chip_variation = 0.3;
  Tessellation tessellation = Tessellation::delaunay;
  int subdivisions = 0;  // each triangle into four, this many times, before the detail stage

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

// Every parameter parse_params() accepts, in canonical key order (rock/schema.hpp).
std::span<const ParamField<Params>> param_fields();

// Presets: names and the parameters they set (as name=value text, parsed like user input).
struct Preset {
  std::string_view name;
  std::string_view settings;  // e.g. "base=icosa movement=edge iterations=3"
  std::string_view help;
};
std::span<const Preset> presets();

// A preset's settings as (name, value) pairs, in the order written ("k=0.3" → {"k", "0.3"}).
std::vector<std::pair<std::string_view, std::string_view>> preset_settings(const Preset& preset);

using RawParam = std::pair<std::string, std::string>;

// Parses user input into Params: defaults, then the preset named by `preset` (if any), then the
// explicit values, which win. Unknown names and duplicates are errors. Fails on the first bad
// parameter, in input order.
Expected<Params> parse_params(std::span<const RawParam> raw);

// Checks every field of an already-built Params against its row: ranges, enum values, bounds
// (phase1 ≤ iterations). parse_params() calls it; a library user who fills Params by hand
// should too, since generate() requires it.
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
std::string_view to_string(Shape);
std::string_view to_string(ColliderKind);
std::string_view to_string(Compress);
std::string_view to_string(Layout);
std::string_view to_string(TextureSize);
int texture_pixels(TextureSize);  // 0, 256 … 2048
std::string_view to_string(Tessellation);
std::string_view to_string(Pose);

// File extension and MIME type of a body format.
std::string_view file_extension(Format);
std::string_view mime_type(Format);

}  // namespace rock
