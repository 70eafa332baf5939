// The mesh parameter table, presets, strict parsing and validation (rock/params.hpp).
//
// Every value is parsed by its row (rock/schema.hpp, std::from_chars, finite, nothing trailing).
#include "rock/params.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>

#include "rock/chip.hpp"

namespace rock {
namespace {

// The names of each enum's values, in the enum's order: the rows' values and to_string().
constexpr std::string_view kMethods[] = {"inflate", "chip"};
constexpr std::string_view kBases[] = {"tetra", "octa", "icosa", "cube"};
constexpr std::string_view kMovements[] = {"edge", "half"};
constexpr std::string_view kFormats[] = {"glb", "gltf", "obj"};
constexpr std::string_view kNormals[] = {"smooth", "flat", "mix"};
constexpr std::string_view kMaterials[] = {"granite", "basalt", "sandstone", "limestone", "gem"};
constexpr std::string_view kShapes[] = {"any", "equant", "disc", "rod", "blade"};
constexpr std::string_view kColliders[] = {"none", "hull", "box"};
constexpr std::string_view kCompress[] = {"none", "quantize", "meshopt"};
constexpr std::string_view kLayouts[] = {"gltf", "godot3"};
constexpr std::string_view kTextureSizes[] = {"0", "256", "512", "1024", "2048"};
constexpr std::string_view kTessellations[] = {"delaunay", "subdivide", "earclip", "sharpest"};
constexpr std::string_view kPoses[] = {"lying", "standing"};

constexpr std::array kPresets = {
    Preset{"boulder", "base=icosa movement=edge iterations=5 relief=0.02 weathering=0.2 material=granite",
           "a weathered granite boulder: icosahedron, local movement (4.4.1), self-affine relief"},
    Preset{"pebble",
           "base=icosa movement=edge iterations=2 k=0.25 growth=0.6,0.9 squash_y=0.45,0.6 squash_z=0.6,0.8 "
           "shape=disc normals=smooth material=basalt",
           "a smooth flat basalt pebble, 2 steps (fig. 15)"},
    Preset{"chunky",
           "base=icosa movement=edge iterations=5 phase1=2 k=0.3 growth=0.2,1.6 facets=0.5 cracks=0.6 relief=0.015 "
           "weathering=0.1 crease=45 material=granite",
           "two full and three half steps with wide growth (fig. 31), broken into fracture facets and crevices"},
    Preset{"lumpy",
           "base=icosa movement=edge iterations=5 phase1=2 k=0.3 growth=0.3,1.5 roughness=0.02 relief=0.02 "
           "cracks=0.3 crease=45 material=sandstone",
           "two full and three half steps, strong features, sandstone (fig. 32)"},
    Preset{"menhir",
           "base=icosa movement=edge iterations=5 phase1=3 k=0.25 growth=0.4,1.2 shape=rod pose=standing "
           "roughness=0.01 relief=0.015 hurst=0.7 facets=0.3 weathering=0.3 material=granite",
           "a long standing stone: rod-shaped, upright"},
    Preset{"gem",
           "base=icosa movement=edge iterations=4 growth=0.8,1 squash_y=0.5,0.7 squash_z=0.7,1 shape=equant "
           "facets=0.4 normals=flat material=gem",
           "a faceted gemstone: planar facets meeting in sharp edges, a glossy material (5.1.2)"},
    Preset{"block",
           "method=chip box=1,0.65,0.8 box_variation=0.5 chips=8 rounds=1 chip_depth=0.25 chip_variation=0.8 "
           "subdivisions=2 relief=0.015 hurst=0.6 material=limestone",
           "an angular limestone block chipped at a few corners: crisp edges, rough fracture faces"},
    Preset{"slab",
           "method=chip box=1,0.22,0.8 box_variation=0.25 chips=4 rounds=1 chip_depth=0.3 chip_variation=0.5 "
           "subdivisions=2 bedding=1 relief=0.01 hurst=0.7 material=sandstone",
           "a flat sandstone slab with broken-off corners and its bedding in the geometry"},
    Preset{"shard",
           "method=chip shape=blade chips=8 rounds=1 chip_depth=0.4 chip_variation=0.5 unit=0.05 subdivisions=2 "
           "facets=0.15 conchoidal=0.8 relief=0.012 hurst=0.6 roughness=0.01 material=basalt",
           "a long, flat basalt shard, blade-shaped, with conchoidal fracture faces"},
    Preset{"eroded",
           "method=chip box=1,0.6,0.75 box_variation=0.5 chips=8 rounds=3 chip_depth=0.32 chip_variation=0.8 "
           "unit=0.06 subdivisions=2 weathering=0.7 relief=0.02 hurst=0.55 roughness=0.01 material=limestone",
           "a limestone stone from several rounds of chipping, worn round"},
    Preset{"talus",
           "base=icosa movement=edge iterations=5 phase1=2 k=0.25 growth=0.5,1.3 facets=0.85 cracks=0.4 "
           "relief=0.012 hurst=0.75 crease=40 material=basalt",
           "angular broken rock of scree slopes: fracture facets with sharp edges, the most common rock in games"},
};
constexpr auto kPresetNames = [] {
  std::array<std::string_view, kPresets.size()> names{};
  for (std::size_t i = 0; i < kPresets.size(); ++i) names[i] = kPresets[i].name;
  return names;
}();

using P = Params;
constexpr Applies kInflate = Applies::inflate, kChip = Applies::chip;

// The table, in canonical key order: the key text lists its fields in exactly this order.
constexpr std::array kFields = {
    input_only<P>("preset", kPresetNames, "named defaults; explicit parameters override them"),
    enumeration<&P::method>("method", kMethods,
                            "sphere inflation (thesis 3.2) or segmented edges + corner chipping (3.3)"),
    enumeration<&P::shape>("shape", kShapes,
                           "Zingg class the proportions are drawn from by the seed; any leaves them to the "
                           "method's own parameters (squash, box)"),
    enumeration<&P::base>("base", kBases, "base solid of sphere inflation (3.2.1)").only_for(kInflate),
    integer<&P::iterations>("iterations", 0, 8, "subdivision steps; inflation gives exactly B·4^iterations triangles")
        .only_for(kInflate),
    integer<&P::phase1>("phase1", 0, 8, "steps of full growth; later steps grow half as much (3.2.1 Phases)")
        .only_for(kInflate)
        .bounded_by("iterations"),
    enumeration<&P::movement>("movement", kMovements,
                              "local edge-length movement M = L·k (eq. 3) or global half-distance movement (eq. 2)")
        .only_for(kInflate),
    number<&P::k>("k", 0, 1, "edge-length fraction for movement=edge").only_for(kInflate).when("movement", "edge"),
    boolean<&P::smoothing>("smoothing", "recursive smoothing: movement × 1/step (eq. 5)").only_for(kInflate),
    pair<&P::growth>("growth", 0, 2, "range of the random factor R on vertex movement (eq. 4)").only_for(kInflate),
    pair<&P::squash_y>("squash_y", 0.05, 1, "random y scale of the base vertices (3.2.1 Randomization)")
        .only_for(kInflate),
    pair<&P::squash_z>("squash_z", 0.05, 1, "random z scale of the base vertices (3.2.1 Randomization)")
        .only_for(kInflate),
    triple<&P::box>("box", 0.1, 1, "relative box dimensions, scaled so the longest is 1 (3.3), for shape=any")
        .only_for(kChip)
        .when("shape", "any"),
    number<&P::box_variation>("box_variation", 0, 0.5,
                              "random relative variation of each box dimension by the seed, for shape=any")
        .only_for(kChip)
        .when("shape", "any"),
    number<&P::unit>("unit", 0.02, 0.5,
                     "S_unit, the edge segment length relative to the box (3.3.1); smaller means more triangles")
        .only_for(kChip),
    number<&P::jitter>("jitter", 0, 0.5, "random shift of segment points along their edge, a fraction of S_unit")
        .only_for(kChip),
    integer<&P::chips>("chips", 0, 8,
                       "most corners chipped per round (3.3.6); the seed chips between half of them and all")
        .only_for(kChip),
    integer<&P::rounds>("rounds", 0, 6,
                        "rounds of chipping: the first chips the box's corners, each later one breaks a plane across "
                        "the corners the last one made")
        .only_for(kChip),
    number<&P::chip_depth>("chip_depth", 0.05, 0.45, "fraction of each feature edge cut away at a corner")
        .only_for(kChip),
    number<&P::chip_variation>("chip_variation", 0, 0.9,
                               "random relative variation of chip_depth per rock, and again per edge")
        .only_for(kChip),
    integer<&P::subdivisions>("subdivisions", 0, 4,
                              "each triangle of the tessellated polytope split into four this many times (the "
                              "surface unchanged), so the detail stage has a resolution to work at; from 2 on, the "
                              "levels of detail are these steps")
        .only_for(kChip),
    enumeration<&P::tessellation>(
        "tessellation", kTessellations,
        "face tessellation: refined Delaunay, recursive subdivision (3.3.4), ear clipping (3.3.2), sharpest (3.3.3)")
        .only_for(kChip),
    number<&P::roughness>("roughness", 0, 0.25, "final fractal-noise displacement as a fraction of the size (5.1.2)"),
    number<&P::relief>("relief", 0, 0.1,
                       "self-affine relief: about the RMS of a fractal displacement, a fraction of the size; "
                       "no octave under 1.5 edge lengths (the finer ones are the bump's and the normal map's)"),
    number<&P::hurst>("hurst", 0.5, 1,
                      "roughness exponent of relief: each halving of scale keeps 2^-hurst of the amplitude "
                      "(fractured granite, basalt, sandstone: about 0.8)")
        .unless("relief", "0"),
    number<&P::facets>("facets", 0, 1, "fracture facets: planar faces cut into the surface, as a share of the deepest"),
    number<&P::cracks>("cracks", 0, 1, "crevices between the fracture cells, as a share of the deepest"),
    number<&P::bedding>("bedding", 0, 1, "sedimentary bedding: ledges and grooves along a seeded bedding plane"),
    number<&P::conchoidal>("conchoidal", 0, 1,
                           "conchoidal fracture: each face of the chipped polytope scooped around a seeded point of "
                           "impact, with concentric ripples, its rims kept sharp (flint, obsidian, basalt shards)")
        .only_for(kChip),
    number<&P::weathering>("weathering", 0, 1,
                           "rounding of edges and corners (facets, chips) and wear of the finest relief"),
    enumeration<&P::pose>("pose", kPoses, "lying: the longest axis horizontal; standing: vertical (a menhir)"),
    number<&P::size>("size", 0.01, 1000, "longest extent of the rock, in metres"),
    enumeration<&P::format>("format", kFormats, "body format; over HTTP the Accept header decides when it is absent")
        .not_in_key(),
    enumeration<&P::normals>("normals", kNormals, "exported normals; mix interpolates flat and smooth by mix (3.4.2)"),
    number<&P::crease>(
        "crease", 0, 180,
        "smooth normals are split where faces' normals differ by more than this many degrees (180: never); "
        "method=chip always splits them along its feature edges")
        .only_for(kInflate)
        .when("normals", "smooth"),
    number<&P::mix>("mix", 0, 1, "flat (0) ↔ phong (1) interpolation, for normals=mix and previews")
        .when("normals", "mix"),
    enumeration<&P::material>(
        "material", kMaterials,
        "the rock's material: its preview shader and its exported PBR colour and roughness (5.1.2)"),
    integer<&P::lod>("lod", 0, 4,
                     "level of detail: about ½^lod of the full rock's triangles (the rock's own coarser subdivision "
                     "steps from iterations=3 or subdivisions=2 on; else meshopt_simplify)"),
    boolean<&P::lods>("lods", "glTF: every coarser level too, as nodes <name>_LOD1 … under MSFT_lod on <name>_LOD0"),
    enumeration<&P::collider>("collider", kColliders,
                              "collision shape shipped with the rock: none, its convex hull, or its oriented box"),
    integer<&P::hull_vertices>("hull_vertices", 4, 255,
                               "most vertices of collider=hull (PhysX allows 255); it still contains every vertex")
        .when("collider", "hull"),
    enumeration<&P::compress>("compress", kCompress,
                              "glTF vertex data: floats, quantized (KHR_mesh_quantization), or quantized and "
                              "meshopt-compressed (EXT_meshopt_compression)"),
    enumeration<&P::layout>("layout", kLayouts,
                            "glTF node layout: gltf (a root node with the rigid body, the levels under MSFT_lod and "
                            "a collider only physics reads, OMI_physics_shape) or godot3 (Godot 3's import hints: "
                            "the collider as a <name>-convcolonly mesh; no levels, no compression)"),
    enumeration<&P::textures>("textures", kTextureSizes,
                              "glTF: a UV atlas and baked PBR maps (base colour, normal, occlusion/roughness/metallic) "
                              "of this many pixels square, embedded as PNG; 0 = none"),
    number<&P::density>("density", 500, 8000,
                        "kg/m³ for the rigid body's mass and inertia (granite 2,700; pumice 500, iron ore 5,000+)"),
    integer<&P::seed>("seed", 0, UINT64_MAX, "random seed; the same parameters give byte-identical output"),
};

// An enum's name; "?" for a value outside the enum (a hand-filled Params that validate() rejects).
template <class E, std::size_t N>
std::string_view name_of(const std::string_view (&names)[N], E e) {
  const auto i = static_cast<std::size_t>(e);
  return i < N ? names[i] : "?";
}

const ParamField<P>* field(std::string_view name) { return find_field<P>(kFields, name); }

ParamError unknown(std::string_view name) {
  return {std::string(name.substr(0, 64)), "unknown parameter '" + std::string(name.substr(0, 64)) + "'"};
}

// The parameters being resolved, and where each value came from, for the bound rule.
enum class Source { none, preset, user };
struct Draft {
  Params p;
  std::array<Source, kFields.size()> source{};
};

std::optional<ParamError> set_param(Draft& d, std::string_view name, std::string_view text, Source source) {
  const ParamField<P>* f = field(name);
  if (!f || !f->stored) return unknown(name);
  const auto v = parse_value(*f, text);
  if (!v) return ParamError{std::string(f->name), value_error(*f, text)};
  f->set(d.p, *v);
  d.source[static_cast<std::size_t>(f - kFields.data())] = source;
  return std::nullopt;
}

const Preset* find_preset(std::string_view name) {
  for (const auto& p : kPresets)
    if (p.name == name) return &p;
  return nullptr;
}

// Applies "name=value name=value" settings of a preset. They are ours, so a failure is a bug;
// it is still reported as a value rather than asserted.
std::optional<ParamError> apply_preset(Draft& d, const Preset& preset) {
  for (const auto& [name, value] : preset_settings(preset))
    if (auto e = set_param(d, name, value, Source::preset)) return e;
  return std::nullopt;
}

// A bounded field (phase1 ≤ iterations) defaults to its bound; a preset's value shrinks with a
// smaller bound, the user's own value never does (validate() rejects it instead).
void resolve_bounds(Draft& d) {
  for (std::size_t i = 0; i < kFields.size(); ++i) {
    const auto& f = kFields[i];
    if (f.bound.empty()) continue;
    const std::uint64_t bound = field(f.bound)->get(d.p).integer;
    ParamValue v = f.get(d.p);
    if (d.source[i] == Source::none)
      v.integer = bound;
    else if (d.source[i] == Source::preset)
      v.integer = std::min(v.integer, bound);
    f.set(d.p, v);
  }
}

}  // namespace

std::span<const ParamField<Params>> param_fields() { return kFields; }
std::span<const Preset> presets() { return kPresets; }

std::vector<std::pair<std::string_view, std::string_view>> preset_settings(const Preset& preset) {
  std::vector<std::pair<std::string_view, std::string_view>> out;
  std::string_view rest = preset.settings;
  while (!rest.empty()) {
    const auto space = rest.find(' ');
    const std::string_view item = rest.substr(0, space);
    rest = space == std::string_view::npos ? std::string_view{} : rest.substr(space + 1);
    const auto eq = item.find('=');
    out.emplace_back(item.substr(0, eq), eq == std::string_view::npos ? std::string_view{} : item.substr(eq + 1));
  }
  return out;
}

Expected<Params> parse_params(std::span<const RawParam> raw) {
  // Names must be known and unique before anything is applied, so that the error names the
  // parameter the user actually got wrong.
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const std::string& name = raw[i].first;
    if (!field(name)) return unknown(name);
    for (std::size_t j = 0; j < i; ++j)
      if (raw[j].first == name) return ParamError{name, name + " is given more than once"};
  }

  Draft d;
  for (const auto& [name, value] : raw) {
    if (name != "preset") continue;
    const Preset* preset = find_preset(value);
    if (!preset) return ParamError{"preset", value_error(*field("preset"), value)};
    if (auto e = apply_preset(d, *preset)) return *e;
  }
  for (const auto& [name, value] : raw)
    if (name != "preset")
      if (auto e = set_param(d, name, value, Source::user)) return *e;
  resolve_bounds(d);
  if (auto e = validate(d.p)) return *e;
  return d.p;
}

std::optional<ParamError> validate(const Params& p) {
  for (const auto& f : kFields) {
    if (!f.stored) continue;
    const ParamValue v = f.get(p);
    if (!in_range(f, v)) return ParamError{std::string(f.name), value_error(f, format_value(f, v))};
    if (!f.bound.empty()) {
      const std::uint64_t bound = field(f.bound)->get(p).integer;
      if (v.integer > bound)
        return ParamError{std::string(f.name), std::string(f.name) + " must be an integer in 0 … " +
                                                   std::string(f.bound) + " (" + std::to_string(bound) + "), got '" +
                                                   std::to_string(v.integer) + "'"};
    }
  }
  if (p.textures != TextureSize::none) {
    const std::string given = "textures=" + std::string(to_string(p.textures));
    if (p.format == Format::obj)
      return ParamError{"textures", given + " needs format=glb or gltf: OBJ has no place for the baked maps"};
    if (p.lods && p.normals != Normals::smooth)
      return ParamError{"textures", given +
                                        " with lods=true needs normals=smooth: flat and mixed normals give every "
                                        "triangle its own vertices, which the levels could not share"};
  }
  if (p.layout == Layout::godot3) {
    // Godot 3 reads neither MSFT_lod (it would draw every level at once) nor the compression
    // extensions (it draws quantized positions unscaled and meshopt buffers as nothing): refuse
    // here rather than hand it a file it shows wrong.
    if (p.lods)
      return ParamError{"layout",
                        "layout=godot3 allows lods=false only: Godot 3 has no levels of detail and would "
                        "draw every level at once; ask each level with lod=0 … 4"};
    if (p.compress != Compress::none)
      return ParamError{"layout",
                        "layout=godot3 allows compress=none only: Godot 3 reads neither "
                        "KHR_mesh_quantization nor EXT_meshopt_compression"};
  }
  return std::nullopt;
}

std::uint64_t triangle_count(const Params& p) {
  if (p.method == Method::chip) {
    // Refined Delaunay triangles have circumradius ≤ 0.8·S_unit and angles ≥ 25° where it can
    // insert points; 0.1·S² is well below their smallest area, so this bounds the count.
    const Vec3 box = chip_box(p);
    const double m = std::max({box.x, box.y, box.z});
    const double x = box.x / m, y = box.y / m, z = box.z / m;
    const double area = 2 * (x * y + y * z + z * x);
    return (static_cast<std::uint64_t>(area / (0.1 * p.unit * p.unit)) + 256) << (2 * p.subdivisions);
  }
  std::uint64_t base = 0;
  switch (p.base) {
    case Base::tetra:
      base = 4;
      break;
    case Base::octa:
      base = 8;
      break;
    case Base::icosa:
      base = 20;
      break;
    case Base::cube:
      base = 12;
      break;
  }
  return base << (2 * p.iterations);
}

std::string_view to_string(Method m) { return name_of(kMethods, m); }
std::string_view to_string(Base b) { return name_of(kBases, b); }
std::string_view to_string(Movement m) { return name_of(kMovements, m); }
std::string_view to_string(Format f) { return name_of(kFormats, f); }
std::string_view to_string(Normals n) { return name_of(kNormals, n); }
std::string_view to_string(Tessellation t) { return name_of(kTessellations, t); }
std::string_view to_string(Pose p) { return name_of(kPoses, p); }
std::string_view to_string(Material m) { return name_of(kMaterials, m); }
std::string_view to_string(Shape s) { return name_of(kShapes, s); }
std::string_view to_string(ColliderKind c) { return name_of(kColliders, c); }
std::string_view to_string(Compress c) { return name_of(kCompress, c); }
std::string_view to_string(Layout l) { return name_of(kLayouts, l); }
std::string_view to_string(TextureSize t) { return name_of(kTextureSizes, t); }
int texture_pixels(TextureSize t) { return t == TextureSize::none ? 0 : 128 << static_cast<int>(t); }
std::string_view file_extension(Format f) { return to_string(f); }
std::string_view mime_type(Format f) {
  switch (f) {
    case Format::glb:
      return "model/gltf-binary";
    case Format::gltf:
      return "model/gltf+json";
    case Format::obj:
      return "model/obj";
  }
  return "application/octet-stream";
}

}  // namespace rock
