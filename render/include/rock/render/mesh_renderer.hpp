// rock/render/mesh_renderer.hpp — draws a rock into an offscreen image with the thesis shaders.
//
// Must be created and used on the thread whose GlContext is current. Owns the shader programs
// (GLSL from shaders/, embedded at build time), the granite 3D noise texture (computed once per
// context from rock::noise_volume_rgba8) and a 4× multisampled framebuffer with depth.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rock/export.hpp"
#include "rock/mesh.hpp"
#include "rock/render/preview_params.hpp"
#include "rock/vertex_buffer.hpp"

namespace rock::render {

struct BakeParams;
struct BakeTiming;
struct BakedMaps;

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // top row first
};

struct RenderTiming {
  double upload_ms = 0, draw_ms = 0, readback_ms = 0;
};

// The granite texture's size (texels a side, RGBA): one for every renderer, since the material's
// noise is sampled from it and so decides the preview's and the baked maps' bytes. rockgen once
// drew with 64³ and rockd with 128³, so their textured files and previews differed.
constexpr int kNoiseSize = 128;

class MeshRenderer {
 public:
  // nullptr with *error when the context lacks what is needed (shaders that fail to compile …).
  // Another noise_size is for benchmarks only: it changes the images.
  static std::unique_ptr<MeshRenderer> create(std::string* error, int noise_size = kNoiseSize);
  ~MeshRenderer();

  // Frames the mesh's bounding box from yaw/pitch and draws it. An empty mesh draws the background.
  // GL errors of the frame are checked after it: *gl_error names them ("GL_OUT_OF_MEMORY"), and
  // is empty when the image is good.
  // `occlusion` (one value per vertex, vertex_occlusion()) may be given when the caller keeps it
  // with the mesh; otherwise it is computed here.
  Image render(const Mesh& mesh, const PreviewParams& params, RenderTiming* timing = nullptr,
               std::string* gl_error = nullptr, const std::vector<float>* occlusion = nullptr);

  // The preview of a textured rock as its file shows it: `surface` (rock/export.hpp:
  // textured_surface) baked with `bake` (bake_params of the rock: the file's maps, byte for byte),
  // then its vertex buffer drawn with those maps as a glTF viewer samples them
  // (shaders/textured.frag). `mesh` frames the view and places the ground, as in render().
  Image render_textured(const Mesh& mesh, const TexturedSurface& surface, const std::vector<float>& occlusion,
                        const BakeParams& bake, const PreviewParams& params, RenderTiming* timing = nullptr,
                        std::string* gl_error = nullptr);

  // The material baked into the atlas of a textured vertex buffer (rock/render/texture_bake.hpp),
  // dilated. `occlusion` holds one value per mesh vertex (vb.source indexes it).
  BakedMaps bake(const Mesh& mesh, const VertexBuffer& vb, const std::vector<float>& occlusion,
                 const BakeParams& params, BakeTiming* timing = nullptr, std::string* gl_error = nullptr);

  double noise_ms() const { return noise_ms_; }  // 3D texture precomputation (thesis 4.5: 610 ms at 64³)
  int noise_size() const { return noise_size_; }

 private:
  MeshRenderer() = default;
  struct Gl;
  struct Frame;
  // Clears, draws the rock with program `program_kind` (its common uniforms set, then
  // `draw_rock`), the ground, and reads the image back.
  Image draw_frame(const Frame& frame, const PreviewParams& params, double upload_ms, RenderTiming* timing,
                   std::string* gl_error, int program_kind, const std::function<void()>& draw_rock);
  std::unique_ptr<Gl> gl_;
  double noise_ms_ = 0;
  int noise_size_ = 0;
};

}  // namespace rock::render
