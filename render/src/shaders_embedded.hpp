// The GLSL files of shaders/, compiled into the library (cmake/embed.cmake).
#pragma once
#include <string_view>

namespace rock::render::embedded {
extern const std::string_view rock_vert, lighting_glsl, materials_glsl, material_frag, green_frag, normals_frag,
    ground_frag, bake_vert, bake_frag, textured_vert, textured_frag;
}
