// The rock's material (thesis 3.4.3 and 5.1.2: "different procedural shaders for different
// types of rock"), drawn from the project's own gradient noise: `noise_volume` holds four octaves
// (4, 8, 16 and 32 lattice cells across the tile, in R, G, B, A; 0.5 = zero) and `bump_volume`
// the bump height with its analytic gradient (core/src/noise.cpp). Texture coordinates are object
// space in metres times `grain`, so a bigger rock has more grains. Each material draws its
// pattern around `base_color`, the mean colour its glTF export carries (core/src/material.cpp).
uniform sampler3D noise_volume;
uniform sampler3D bump_volume;
uniform int material;     // rock::Material: granite, basalt, sandstone, limestone, gem
uniform vec3 base_color;  // linear
uniform float roughness;
uniform float grain;      // texture repeats per metre
uniform float bump;       // 0 … 1
uniform vec3 bedding;     // object space: the normal of a sandstone's bedding planes
uniform float fine_wavelength;  // metres: the first relief octave the mesh cannot hold (rock/detail.hpp)
uniform float fine_amplitude;   // metres at that octave; 0: the rock has no relief
uniform float fine_gain;        // amplitude ratio per octave, 2^-hurst
uniform float variant;    // 0 … 1 from the seed: pink or white feldspar, a basalt's tint

// A band edge that stays a pixel wide at any distance (no aliasing into pepper).
float band(float edge, float x) {
  float w = max(fwidth(x), 1e-4);
  return smoothstep(edge - w, edge + w, x);
}

struct Surface {
  vec3 albedo;
  float bump;      // relative bump strength of this material
  float specular;  // 0: none
};

// Granite: an interlocking mosaic of feldspar (about half; white or pink), smoky quartz (a third)
// and dark biotite/hornblende (a sixth), with sparse mica glints among the dark grains.
Surface granite(vec4 n) {
  float m = n.a * 0.6 + n.b * 0.4 + (n.g - 0.5) * 0.1;
  vec3 feldspar = base_color * mix(vec3(1.40, 1.38, 1.34), vec3(1.62, 1.20, 1.05), step(0.5, variant));
  vec3 quartz = base_color * vec3(0.78, 0.80, 0.84);
  vec3 dark = base_color * 0.22;
  vec3 c = mix(feldspar, quartz, band(0.5, m));
  c = mix(c, dark, band(0.585, m));
  c *= 1.0 + (n.r - 0.5) * 0.25;  // a faint mottling across the rock
  float glint = band(0.6, m) * band(0.72, n.a);
  return Surface(c, 1.0, glint * 0.5);
}

// Basalt: dark and fine, a slight tint from the seed, and a few round vesicles.
Surface basalt(vec4 n) {
  vec3 tint = mix(vec3(1.0, 1.0, 1.05), vec3(1.08, 1.0, 0.95), variant);
  vec3 c = base_color * tint * (1.0 + (n.a - 0.5) * 1.4 + (n.b - 0.5) * 0.6 + (n.g - 0.5) * 0.4);
  float vesicle = band(0.69, n.b * 0.8 + n.a * 0.2);
  c = mix(c, base_color * 0.35, vesicle);
  return Surface(c, 0.6, 0.0);
}

// Sandstone: bedded along a seeded plane, bands of lighter and redder sand with thin dark laminae.
Surface sandstone(vec4 n, vec3 p) {
  float t = dot(p, bedding) * 3.0 + (n.r - 0.5) * 0.35 + (n.g - 0.5) * 0.12;
  float f = fract(t);
  float tri = abs(f * 2.0 - 1.0);
  vec3 light = base_color * vec3(1.15, 1.18, 1.22);
  vec3 red = base_color * vec3(1.0, 0.84, 0.76);
  vec3 c = mix(red, light, smoothstep(0.15, 0.85, tri));
  c = mix(c, base_color * 0.62, 1.0 - band(0.06, f));  // a lamina
  c *= 1.0 + (n.a - 0.5) * 0.35;                           // the sand's own grain
  return Surface(c, 0.8, 0.0);
}

// Limestone: pale, softly mottled, stained yellow in places, with small weathered pits.
Surface limestone(vec4 n) {
  vec3 c = base_color * (1.0 + (n.r - 0.5) * 0.5 + (n.g - 0.5) * 0.35 + (n.a - 0.5) * 0.2);
  c = mix(c, c * vec3(1.04, 0.95, 0.78), band(0.56, n.r));
  float pit = band(0.65, n.a * 0.7 + n.b * 0.3);
  c = mix(c, base_color * 0.45, pit);
  return Surface(c, 1.2, 0.0);
}

// Gem: glassy green with a faint inner cloudiness, and a sharp highlight.
Surface gem(vec4 n) {
  return Surface(base_color * (0.8 + (n.g - 0.5) * 0.8), 0.0, 1.0);
}

// The material's surface at a 3D texture coordinate (object space in metres times `grain`).
Surface surface_at(vec3 coord) {
  vec4 n = texture(noise_volume, coord);
  if (material == 0) return granite(n);
  if (material == 1) return basalt(n);
  if (material == 2) return sandstone(n, coord);
  if (material == 3) return limestone(n);
  return gem(n);
}

// The relief octaves the mesh cannot hold, continuing the geometry's series (rock/detail.hpp), as
// the slope they add. bump_volume's height h = ½·n16 + ½·n32 (RMS about 0.16) has its gradient
// in RGB per tile side; a tile spans 8 of an octave's wavelengths (16 noise cells, two a
// wavelength, as the geometry's octaves). Octaves under about four pixels fade out, so a distant
// rock is not pepper.
vec3 fine_relief_gradient(vec3 position) {
  vec3 g = vec3(0.0);
  float wavelength = fine_wavelength, amplitude = fine_amplitude;
  float footprint = max(length(fwidth(position)), 1e-6);
  for (int o = 0; o < 4; ++o) {
    float tile = 8.0 * wavelength;
    float seen = clamp(wavelength / (8.0 * footprint) - 0.5, 0.0, 1.0);
    g += texture(bump_volume, position / tile + vec3(0.37 * float(o))).rgb * (seen * amplitude / (0.16 * tile));
    wavelength *= 0.5;
    amplitude *= fine_gain;
  }
  return g;
}

// The material's own grain, about 10 mm of height per unit of noise at grain 1 (its gradient
// per metre is the texture's per tile times grain), and the relief the mesh cannot hold, both
// scaled by `bump` (0.5 by default: the finest relief at a quarter of its amplitude, as a mip-mapped
// normal map shows it from a few metres).
vec3 bump_gradient(vec3 coord, vec3 position, Surface s) {
  vec3 grain_slope = texture(bump_volume, coord).rgb * (grain * 0.01 * s.bump);
  vec3 relief_slope = fine_amplitude > 0.0 ? 0.5 * fine_relief_gradient(position) : vec3(0.0);
  return bump * (grain_slope + relief_slope);
}
