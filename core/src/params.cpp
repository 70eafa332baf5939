// Parameter parsing, presets and validation (shared/CONTRACT.md, "Parameters").
//
// Every value is parsed by rock/strict_number.hpp (std::from_chars, finite, nothing trailing).
#include "rock/params.hpp"

#include <array>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <string>

#include "rock/strict_number.hpp"

namespace rock {
namespace {

constexpr int kMaxIterations = 8;

constexpr std::array kSpecs = {
    ParamSpec{"seed", "integer", "0 … 18446744073709551615", "0", "random seed; the same parameters give byte-identical output"},
    ParamSpec{"preset", "enum", "boulder|pebble|chunky|lumpy|gem|block|slab|eroded", "none", "named defaults; explicit parameters override them"},
    ParamSpec{"method", "enum", "inflate|chip", "inflate", "sphere inflation (thesis 3.2) or segmented edges + corner chipping (3.3)"},
    ParamSpec{"base", "enum", "tetra|octa|icosa|cube", "icosa", "base solid of sphere inflation (3.2.1)"},
    ParamSpec{"iterations", "integer", "0 … 8", "4", "subdivision steps; inflation gives exactly B·4^iterations triangles"},
    ParamSpec{"phase1", "integer", "0 … iterations", "iterations", "steps of full growth; later steps grow half as much (3.2.1 Phases)"},
    ParamSpec{"movement", "enum", "edge|half", "edge", "local edge-length movement M = L·k (eq. 3) or global half-distance movement (eq. 2)"},
    ParamSpec{"k", "number", "0 … 1", "0.2", "edge-length fraction for movement=edge"},
    ParamSpec{"smoothing", "boolean", "true|false", "true", "recursive smoothing: movement × 1/step (eq. 5)"},
    ParamSpec{"growth", "interval", "lo,hi within 0 … 2", "0.5,1", "range of the random factor R on vertex movement (eq. 4)"},
    ParamSpec{"squash_y", "interval", "lo,hi within 0.05 … 1", "0.333,0.667", "random y scale of the base vertices (3.2.1 Randomization)"},
    ParamSpec{"squash_z", "interval", "lo,hi within 0.05 … 1", "0.5,1", "random z scale of the base vertices (3.2.1 Randomization)"},
    ParamSpec{"roughness", "number", "0 … 0.25", "0", "final fractal-noise displacement as a fraction of the size (5.1.2)"},
    ParamSpec{"size", "number", "0.01 … 1000", "1", "longest extent of the rock, in metres"},
    ParamSpec{"format", "enum", "glb|gltf|obj", "glb", "body format"},
    ParamSpec{"normals", "enum", "smooth|flat|mix", "smooth", "exported normals; mix interpolates flat and smooth by mix (3.4.2)"},
    ParamSpec{"mix", "number", "0 … 1", "0.5", "flat↔phong interpolation for normals=mix"},
    ParamSpec{"material", "enum", "granite|gem", "granite", "exported PBR material: rough granite grey, or a glossy gem (5.1.2)"},
    ParamSpec{"box", "triple", "x,y,z each within 0.1 … 1", "1,0.75,0.55", "method=chip: relative box dimensions (3.3)"},
    ParamSpec{"unit", "number", "0.02 … 0.5", "0.08", "method=chip: S_unit, the edge segment length relative to the box (3.3.1)"},
    ParamSpec{"jitter", "number", "0 … 0.5", "0.2", "method=chip: random shift of segment points along their edge, a fraction of S_unit"},
    ParamSpec{"chips", "integer", "0 … 8", "3", "method=chip: corners chipped per round (3.3.6)"},
    ParamSpec{"rounds", "integer", "0 … 6", "1", "method=chip: rounds of chipping, each on the corners the last made"},
    ParamSpec{"chip_depth", "number", "0.05 … 0.45", "0.25", "method=chip: fraction of each feature edge cut away at a corner"},
    ParamSpec{"chip_variation", "number", "0 … 0.9", "0.3", "method=chip: random relative variation of chip_depth per edge"},
    ParamSpec{"tessellation", "enum", "delaunay|subdivide|earclip|sharpest", "delaunay", "method=chip: face tessellation (refined Delaunay; 3.3.4; 3.3.2; 3.3.3)"},
};

constexpr std::array kPresets = {
    Preset{"boulder", "base=icosa movement=edge iterations=3", "a rounded boulder: icosahedron, local movement, 3 steps (4.4.1)"},
    Preset{"pebble", "base=icosa movement=edge iterations=2 k=0.25 growth=0.6,0.9 squash_y=0.45,0.6 squash_z=0.6,0.8 normals=smooth",
           "a smooth oval pebble, 2 steps (fig. 15)"},
    Preset{"chunky", "base=icosa movement=edge iterations=3 phase1=2 k=0.3 growth=0.2,1.6", "two full and one half step with wide growth (fig. 31)"},
    Preset{"lumpy", "base=icosa movement=edge iterations=4 phase1=2 k=0.3 growth=0.3,1.5 roughness=0.02", "two full and two half steps, strong features (fig. 32)"},
    Preset{"gem", "base=icosa movement=edge iterations=2 growth=0.8,1 squash_y=0.5,0.7 squash_z=0.7,1 normals=flat material=gem",
           "a smooth faceted gemstone with a glossy material (5.1.2)"},
    Preset{"block", "method=chip box=1,0.8,0.65 chips=3 rounds=1 chip_depth=0.22", "an angular block chipped at a few corners, crisp faces"},
    Preset{"slab", "method=chip box=1,0.8,0.22 chips=4 rounds=1 chip_depth=0.3 chip_variation=0.5", "a flat slab with broken-off corners"},
    Preset{"eroded", "method=chip box=1,0.8,0.7 chips=8 rounds=3 chip_depth=0.32 unit=0.06 roughness=0.01", "a rounder stone from several rounds of chipping"},
};

std::string join(std::string_view a, std::string_view b, std::string_view c = {}) {
  std::string s(a);
  s += b;
  s += c;
  return s;
}

ParamError range_error(std::string_view name, std::string_view what, std::string_view got) {
  const ParamSpec* spec = nullptr;
  for (const auto& s : kSpecs)
    if (s.name == name) spec = &s;
  std::string detail = join(name, " must be ", what);
  if (spec) detail += join(" ", spec->range);
  detail += join(", got '", got.substr(0, 64), got.size() > 64 ? "…'" : "'");
  return {std::string(name), std::move(detail)};
}

std::optional<ParamError> set_number(std::string_view name, std::string_view text, double lo, double hi, double& out) {
  double v;
  if (!parse_strict(text, v) || v < lo || v > hi) return range_error(name, "a number in", text);
  out = v + 0.0;  // + 0.0 folds -0 into +0, so "-0" and "0" have one canonical key
  return std::nullopt;
}

std::optional<ParamError> set_interval(std::string_view name, std::string_view text, double lo, double hi, Interval& out) {
  const auto comma = text.find(',');
  Interval v;
  if (comma == std::string_view::npos || !parse_strict(text.substr(0, comma), v.lo) ||
      !parse_strict(text.substr(comma + 1), v.hi) || v.lo < lo || v.hi > hi || v.lo > v.hi)
    return range_error(name, "two numbers with lo ≤ hi as", text);
  out = {v.lo + 0.0, v.hi + 0.0};
  return std::nullopt;
}

std::optional<ParamError> set_bool(std::string_view name, std::string_view text, bool& out) {
  if (text == "true") out = true;
  else if (text == "false") out = false;
  else return range_error(name, "one of", text);
  return std::nullopt;
}

template <class E, std::size_t N>
std::optional<ParamError> set_enum(std::string_view name, std::string_view text, const std::array<E, N>& values, E& out) {
  for (E e : values)
    if (to_string(e) == text) {
      out = e;
      return std::nullopt;
    }
  return range_error(name, "one of", text);
}

// The parameters being resolved: phase1 stays unset until the end, so that its default
// (= iterations) follows whatever iterations ends up being.
struct Draft {
  Params p;
  std::optional<int> phase1;
  bool phase1_from_preset = false;
};

std::optional<ParamError> set_param(Draft& d, std::string_view name, std::string_view text) {
  Params& p = d.p;
  if (name == "seed") {
    if (!parse_strict(text, p.seed)) return range_error(name, "an integer in", text);
  } else if (name == "method") {
    if (auto e = set_enum(name, text, std::array{Method::inflate, Method::chip}, p.method)) return e;
  } else if (name == "base") {
    if (auto e = set_enum(name, text, std::array{Base::tetra, Base::octa, Base::icosa, Base::cube}, p.base)) return e;
  } else if (name == "iterations") {
    if (!parse_strict(text, p.iterations) || p.iterations < 0 || p.iterations > kMaxIterations)
      return range_error(name, "an integer in", text);
  } else if (name == "phase1") {
    int v;
    if (!parse_strict(text, v) || v < 0 || v > kMaxIterations) return range_error(name, "an integer in", text);
    d.phase1 = v;
  } else if (name == "movement") {
    if (auto e = set_enum(name, text, std::array{Movement::edge, Movement::half}, p.movement)) return e;
  } else if (name == "k") {
    return set_number(name, text, 0, 1, p.k);
  } else if (name == "smoothing") {
    return set_bool(name, text, p.smoothing);
  } else if (name == "growth") {
    return set_interval(name, text, 0, 2, p.growth);
  } else if (name == "squash_y") {
    return set_interval(name, text, 0.05, 1, p.squash_y);
  } else if (name == "squash_z") {
    return set_interval(name, text, 0.05, 1, p.squash_z);
  } else if (name == "roughness") {
    return set_number(name, text, 0, 0.25, p.roughness);
  } else if (name == "size") {
    return set_number(name, text, 0.01, 1000, p.size);
  } else if (name == "format") {
    return set_enum(name, text, std::array{Format::glb, Format::gltf, Format::obj}, p.format);
  } else if (name == "normals") {
    return set_enum(name, text, std::array{Normals::smooth, Normals::flat, Normals::mix}, p.normals);
  } else if (name == "mix") {
    return set_number(name, text, 0, 1, p.mix);
  } else if (name == "box") {
    // Three numbers x,y,z, each within 0.1 … 1.
    double v[3];
    std::string_view rest = text;
    for (int i = 0; i < 3; ++i) {
      const auto comma = rest.find(',');
      if ((i < 2) == (comma == std::string_view::npos) || !parse_strict(rest.substr(0, comma), v[i]) || v[i] < 0.1 || v[i] > 1)
        return range_error(name, "three numbers", text);
      rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    }
    p.box = {v[0] + 0.0, v[1] + 0.0, v[2] + 0.0};
  } else if (name == "unit") {
    return set_number(name, text, 0.02, 0.5, p.unit);
  } else if (name == "jitter") {
    return set_number(name, text, 0, 0.5, p.jitter);
  } else if (name == "chips") {
    if (!parse_strict(text, p.chips) || p.chips < 0 || p.chips > 8) return range_error(name, "an integer in", text);
  } else if (name == "rounds") {
    if (!parse_strict(text, p.rounds) || p.rounds < 0 || p.rounds > 6) return range_error(name, "an integer in", text);
  } else if (name == "chip_depth") {
    return set_number(name, text, 0.05, 0.45, p.chip_depth);
  } else if (name == "chip_variation") {
    return set_number(name, text, 0, 0.9, p.chip_variation);
  } else if (name == "tessellation") {
    return set_enum(name, text, std::array{Tessellation::delaunay, Tessellation::subdivide, Tessellation::earclip, Tessellation::sharpest}, p.tessellation);
  } else if (name == "material") {
    return set_enum(name, text, std::array{Material::granite, Material::gem}, p.material);
  } else {
    return ParamError{std::string(name.substr(0, 64)), join("unknown parameter '", name.substr(0, 64), "'")};
  }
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
  std::string_view rest = preset.settings;
  while (!rest.empty()) {
    const auto space = rest.find(' ');
    const std::string_view item = rest.substr(0, space);
    rest = space == std::string_view::npos ? std::string_view{} : rest.substr(space + 1);
    const auto eq = item.find('=');
    if (auto e = set_param(d, item.substr(0, eq), item.substr(eq + 1))) return e;
    if (item.substr(0, eq) == "phase1") d.phase1_from_preset = true;
  }
  return std::nullopt;
}

}  // namespace

std::span<const ParamSpec> param_specs() { return kSpecs; }
std::span<const Preset> presets() { return kPresets; }

Expected<Params> parse_params(std::span<const RawParam> raw) {
  // Names must be known and unique before anything is applied, so that the error names the
  // parameter the user actually got wrong.
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const std::string& name = raw[i].first;
    bool known = false;
    for (const auto& s : kSpecs) known |= s.name == name;
    if (!known)
      return ParamError{name.substr(0, 64), join("unknown parameter '", std::string_view(name).substr(0, 64), "'")};
    for (std::size_t j = 0; j < i; ++j)
      if (raw[j].first == name) return ParamError{name, join(name, " is given more than once")};
  }

  Draft d;
  for (const auto& [name, value] : raw) {
    if (name != "preset") continue;
    const Preset* preset = find_preset(value);
    if (!preset) return range_error("preset", "one of", value);
    if (auto e = apply_preset(d, *preset)) return *e;
  }
  for (const auto& [name, value] : raw) {
    if (name == "preset") continue;
    if (name == "phase1") d.phase1_from_preset = false;
    if (auto e = set_param(d, name, value)) return *e;
  }

  // A preset's phase1 shrinks with a smaller explicit iterations; the user's own phase1 never does.
  Params p = d.p;
  p.phase1 = !d.phase1 ? p.iterations : d.phase1_from_preset ? std::min(*d.phase1, p.iterations) : *d.phase1;
  if (auto e = validate(p)) return *e;
  return p;
}

std::optional<ParamError> validate(const Params& p) {
  auto interval_ok = [](Interval v, double lo, double hi) { return v.lo >= lo && v.hi <= hi && v.lo <= v.hi; };
  if (p.iterations < 0 || p.iterations > kMaxIterations)
    return ParamError{"iterations", "iterations must be an integer in 0 … 8, got " + std::to_string(p.iterations)};
  if (p.phase1 < 0 || p.phase1 > p.iterations)
    return ParamError{"phase1", "phase1 must be an integer in 0 … iterations (" + std::to_string(p.iterations) +
                                    "), got " + std::to_string(p.phase1)};
  if (!(p.k >= 0 && p.k <= 1)) return ParamError{"k", "k must be a number in 0 … 1"};
  if (!interval_ok(p.growth, 0, 2)) return ParamError{"growth", "growth must be lo,hi with lo ≤ hi within 0 … 2"};
  if (!interval_ok(p.squash_y, 0.05, 1)) return ParamError{"squash_y", "squash_y must be lo,hi with lo ≤ hi within 0.05 … 1"};
  if (!interval_ok(p.squash_z, 0.05, 1)) return ParamError{"squash_z", "squash_z must be lo,hi with lo ≤ hi within 0.05 … 1"};
  if (!(p.roughness >= 0 && p.roughness <= 0.25)) return ParamError{"roughness", "roughness must be a number in 0 … 0.25"};
  if (!(p.size >= 0.01 && p.size <= 1000)) return ParamError{"size", "size must be a number in 0.01 … 1000"};
  if (!(p.mix >= 0 && p.mix <= 1)) return ParamError{"mix", "mix must be a number in 0 … 1"};
  if (!(p.unit >= 0.02 && p.unit <= 0.5)) return ParamError{"unit", "unit must be a number in 0.02 … 0.5"};
  return std::nullopt;
}

std::uint64_t triangle_count(const Params& p) {
  if (p.method == Method::chip) {
    // Refined Delaunay triangles have circumradius ≤ 0.8·S_unit and angles ≥ 25° where it can
    // insert points; 0.1·S² is well below their smallest area, so this bounds the count.
    const double m = std::max({p.box.x, p.box.y, p.box.z});
    const double x = p.box.x / m, y = p.box.y / m, z = p.box.z / m;
    const double area = 2 * (x * y + y * z + z * x);
    return static_cast<std::uint64_t>(area / (0.1 * p.unit * p.unit)) + 256;
  }
  std::uint64_t base = 0;
  switch (p.base) {
    case Base::tetra: base = 4; break;
    case Base::octa: base = 8; break;
    case Base::icosa: base = 20; break;
    case Base::cube: base = 12; break;
  }
  return base << (2 * p.iterations);
}

std::string_view to_string(Method m) { return m == Method::inflate ? "inflate" : "chip"; }
std::string_view to_string(Base b) {
  switch (b) {
    case Base::tetra: return "tetra";
    case Base::octa: return "octa";
    case Base::icosa: return "icosa";
    case Base::cube: return "cube";
  }
  return "?";
}
std::string_view to_string(Movement m) { return m == Movement::edge ? "edge" : "half"; }
std::string_view to_string(Format f) {
  switch (f) {
    case Format::glb: return "glb";
    case Format::gltf: return "gltf";
    case Format::obj: return "obj";
  }
  return "?";
}
std::string_view to_string(Normals n) {
  switch (n) {
    case Normals::smooth: return "smooth";
    case Normals::flat: return "flat";
    case Normals::mix: return "mix";
  }
  return "?";
}
std::string_view to_string(Tessellation t) {
  switch (t) {
    case Tessellation::delaunay: return "delaunay";
    case Tessellation::subdivide: return "subdivide";
    case Tessellation::earclip: return "earclip";
    case Tessellation::sharpest: return "sharpest";
  }
  return "?";
}
std::string_view to_string(Material m) { return m == Material::granite ? "granite" : "gem"; }
std::string_view file_extension(Format f) { return to_string(f); }
std::string_view mime_type(Format f) {
  switch (f) {
    case Format::glb: return "model/gltf-binary";
    case Format::gltf: return "model/gltf+json";
    case Format::obj: return "model/obj";
  }
  return "application/octet-stream";
}

}  // namespace rock
