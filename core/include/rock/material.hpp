// rock/material.hpp — what each rock material looks like, as plain numbers shared by the glTF
// export (its PBR factors) and the preview shaders (shaders/materials.glsl draws each material's
// pattern around this mean colour), so a GLB in any viewer has the colour of its preview.
#pragma once

#include <array>

#include "rock/params.hpp"

namespace rock {

struct MaterialLook {
  std::array<double, 3> base_color;  // linear RGB, the mean albedo of the pattern
  double roughness;                  // glTF roughness; the preview's specular follows it
  double metallic;
};

// granite: grey with pink feldspar and dark biotite grains; basalt: near black, fine, vesicles;
// sandstone: warm ochre, bedded; limestone: pale, pitted; gem: glossy green glass.
MaterialLook material_look(Material material);

}  // namespace rock
