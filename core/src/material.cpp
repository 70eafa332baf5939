// Mean colours measured by eye against photographs of each stone (linear RGB, so sRGB values of
// about 0.60, 0.58, 0.56 for granite), roughness as a rock's surface reads under one light.
#include "rock/material.hpp"

namespace rock {

MaterialLook material_look(Material material) {
  switch (material) {
    case Material::granite:
      return {{0.31, 0.29, 0.27}, 0.85, 0};
    case Material::basalt:
      return {{0.075, 0.074, 0.078}, 0.8, 0};
    case Material::sandstone:
      return {{0.50, 0.36, 0.24}, 0.95, 0};
    case Material::limestone:
      return {{0.46, 0.44, 0.38}, 0.9, 0};
    case Material::gem:
      return {{0.18, 0.42, 0.32}, 0.08, 0};
  }
  return {{0.5, 0.5, 0.5}, 1, 0};
}

}  // namespace rock
