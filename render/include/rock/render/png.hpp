// rock/render/png.hpp — PNG encoding through libspng, at a fast compression level.
#pragma once

#include <string>

#include "rock/render/mesh_renderer.hpp"

namespace rock::render {
// RGBA8 PNG of the image; opaque images are written as RGB. Empty string on failure.
std::string encode_png(const Image& image);
}  // namespace rock::render
