// Offscreen rendering of a rock with the thesis shaders (section 3.4) on OpenGL 3.3 core.
#include "rock/render/mesh_renderer.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <numbers>

#include "rock/detail.hpp"
#include "rock/material.hpp"
#include "rock/noise.hpp"
#include "rock/occlusion.hpp"
#include "rock/random.hpp"
#include "rock/render/texture_bake.hpp"
#include "rock/shape.hpp"
#include "rock/vertex_buffer.hpp"
#include "shaders_embedded.hpp"

namespace rock::render {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// The GL error name, for logs and for the client ("GL_OUT_OF_MEMORY").
std::string gl_error_name(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default:
      return "GL error 0x" + std::to_string(e);
  }
}

// Every error GL has queued since the last call, by name; empty when there is none.
std::string take_gl_errors() {
  std::string names;
  for (GLenum e = glGetError(), n = 0; e != GL_NO_ERROR && n < 8; e = glGetError(), ++n)
    names += (names.empty() ? "" : ", ") + gl_error_name(e);
  return names;
}

GLuint compile(GLenum type, const std::string& source, std::string* error) {
  const GLuint shader = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    if (error) *error = std::string("shader compilation failed: ") + log;
    glDeleteShader(shader);
    return 0;
  }
  return shader;
}

// A program of `vertex` and the fragment stage `fragment_body` after the shared lighting (and,
// for the material's programs, materials.glsl).
GLuint link(std::string_view vertex, std::string_view fragment_body, bool with_materials, std::string* error) {
  const std::string header = "#version 330 core\n";
  const GLuint vs = compile(GL_VERTEX_SHADER, std::string(vertex), error);
  const GLuint fs =
      compile(GL_FRAGMENT_SHADER,
              header + std::string(embedded::lighting_glsl) +
                  (with_materials ? std::string(embedded::materials_glsl) : std::string()) + std::string(fragment_body),
              error);
  if (!vs || !fs) return 0;
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    if (error) *error = std::string("shader link failed: ") + log;
    glDeleteProgram(program);
    return 0;
  }
  return program;
}

// A linked program and its uniform locations, resolved once at link time.
struct Program {
  GLuint id = 0;
  GLint model_view_projection = -1, normal_to_view = -1, flat_to_phong = -1, grain = -1, wire = -1,
        light_direction = -1, up_direction = -1, noise_volume = -1, bump_volume = -1, material = -1, base_color = -1,
        roughness = -1, bump = -1, bedding = -1, variant = -1, footprint_centre = -1, footprint_radii = -1,
        fine_wavelength = -1, fine_amplitude = -1, fine_gain = -1, detail_normals = -1, has_detail = -1,
        base_color_map = -1, normal_map = -1, orm_map = -1;

  explicit Program(GLuint program) : id(program) {
    auto at = [&](const char* name) { return glGetUniformLocation(id, name); };
    model_view_projection = at("model_view_projection");
    normal_to_view = at("normal_to_view");
    flat_to_phong = at("flat_to_phong");
    grain = at("grain");
    wire = at("wire");
    light_direction = at("light_direction");
    up_direction = at("up_direction");
    noise_volume = at("noise_volume");
    bump_volume = at("bump_volume");
    material = at("material");
    base_color = at("base_color");
    roughness = at("roughness");
    bump = at("bump");
    bedding = at("bedding");
    variant = at("variant");
    footprint_centre = at("footprint_centre");
    footprint_radii = at("footprint_radii");
    fine_wavelength = at("fine_wavelength");
    fine_amplitude = at("fine_amplitude");
    fine_gain = at("fine_gain");
    detail_normals = at("detail_normals");
    has_detail = at("has_detail");
    base_color_map = at("base_color_map");
    normal_map = at("normal_map");
    orm_map = at("orm_map");
  }
  Program() = default;
};

// The programs, by what they draw.
enum ProgramKind {
  kMaterialProgram,
  kGreenProgram,
  kNormalsProgram,
  kGroundProgram,
  kBakeProgram,
  kTexturedProgram,
  kProgramCount
};

// Framebuffers up to this many pixels stay with their render thread for the next preview.
constexpr std::size_t kKeptFramebufferPixels = 1024 * 1024;
// Floats per vertex: position, face normal, vertex normal, barycentric, occlusion.
constexpr int kVertexFloats = 13;
// Floats per vertex of a textured preview: position, normal, tangent (4), uv, barycentric.
constexpr int kTexturedFloats = 15;

// Points the enabled attributes of the bound vertex array at the bound buffer, packed in order.
void set_attributes(std::initializer_list<int> sizes) {
  int stride = 0;
  for (int n : sizes) stride += n;
  GLuint a = 0;
  std::size_t offset = 0;
  for (int n : sizes) {
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(a++, n, GL_FLOAT, GL_FALSE, stride * static_cast<GLsizei>(sizeof(float)),
                          reinterpret_cast<void*>(offset * sizeof(float)));
    offset += static_cast<std::size_t>(n);
  }
}

}  // namespace

struct MeshRenderer::Gl {
  Program programs[kProgramCount];
  GLuint noise_texture = 0, bump_texture = 0;
  GLuint vao = 0, vbo = 0, ground_vao = 0, ground_vbo = 0, textured_vao = 0, textured_vbo = 0;
  GLuint msaa_fbo = 0, msaa_color = 0, msaa_depth = 0, resolve_fbo = 0, resolve_color = 0;
  int fbo_width = 0, fbo_height = 0;

  void resize(int w, int h) {
    if (w == fbo_width && h == fbo_height) return;
    release_framebuffers();
    glGenFramebuffers(1, &msaa_fbo);
    glGenRenderbuffers(1, &msaa_color);
    glGenRenderbuffers(1, &msaa_depth);
    glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_color);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, 4, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_color);
    glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth);
    glRenderbufferStorageMultisample(GL_RENDERBUFFER, 4, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msaa_depth);
    glGenFramebuffers(1, &resolve_fbo);
    glGenRenderbuffers(1, &resolve_color);
    glBindFramebuffer(GL_FRAMEBUFFER, resolve_fbo);
    glBindRenderbuffer(GL_RENDERBUFFER, resolve_color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_color);
    fbo_width = w;
    fbo_height = h;
  }

  ~Gl() {
    for (const Program& p : programs)
      if (p.id) glDeleteProgram(p.id);
    glDeleteTextures(1, &noise_texture);
    glDeleteTextures(1, &bump_texture);
    const GLuint buffers[3] = {vbo, ground_vbo, textured_vbo}, arrays[3] = {vao, ground_vao, textured_vao};
    glDeleteBuffers(3, buffers);
    glDeleteVertexArrays(3, arrays);
    release_framebuffers();
  }

  void release_framebuffers() {
    if (!msaa_fbo) return;
    glDeleteFramebuffers(1, &msaa_fbo);
    glDeleteFramebuffers(1, &resolve_fbo);
    const GLuint renderbuffers[3] = {msaa_color, msaa_depth, resolve_color};
    glDeleteRenderbuffers(3, renderbuffers);
    msaa_fbo = 0;
    fbo_width = fbo_height = 0;
  }
};

namespace {
// The uniforms of materials.glsl: the material's look, the texture scale and bump, and what the
// seed decides. Bedding parallel to the rock's broad faces (a sedimentary stone splits along
// it): the axis of least spread of the solid, tilted up to about 14° by the seed, which also
// picks the variant. Only sandstone has beds, so only it pays for the moments.
// The relief a mesh of mean edge `edge` cannot hold (rock/detail.hpp), for the bump.
FineRelief fine_relief_of(double edge, double relief, double hurst, double weathering, double size) {
  Params rock;
  rock.relief = relief;
  rock.hurst = hurst;
  rock.weathering = weathering;
  rock.size = size;
  return fine_relief(rock, edge);
}

void set_material(GLuint noise_texture, GLuint bump_texture, const Program& program, const Mesh& mesh,
                  Material material, std::uint64_t seed, double grain, double bump, const FineRelief& fine) {
  glUniform1f(program.fine_wavelength, static_cast<float>(fine.wavelength));
  glUniform1f(program.fine_amplitude, static_cast<float>(fine.amplitude));
  glUniform1f(program.fine_gain, static_cast<float>(fine.gain));
  const MaterialLook look = material_look(material);
  glUniform1i(program.material, static_cast<int>(material));
  glUniform3f(program.base_color, float(look.base_color[0]), float(look.base_color[1]), float(look.base_color[2]));
  glUniform1f(program.roughness, static_cast<float>(look.roughness));
  glUniform1f(program.grain, static_cast<float>(grain));
  glUniform1f(program.bump, static_cast<float>(bump));
  Rng rng(seed, 0x626564ull /* "bed" */);
  const Vec3 tilt{rng.uniform(-0.25, 0.25), rng.uniform(-0.25, 0.25), rng.uniform(-0.25, 0.25)};
  const Vec3 flat =
      material == Material::sandstone ? symmetric_eigen(solid_moments(mesh).covariance).axes[2] : Vec3{0, 1, 0};
  const Vec3 bedding = normalize(flat + tilt);
  glUniform3f(program.bedding, float(bedding.x), float(bedding.y), float(bedding.z));
  glUniform1f(program.variant, static_cast<float>(rng.next_unit()));
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_3D, noise_texture);
  glUniform1i(program.noise_volume, 0);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_3D, bump_texture);
  glUniform1i(program.bump_volume, 1);
}
}  // namespace

std::unique_ptr<MeshRenderer> MeshRenderer::create(std::string* error, int noise_size) {
  std::unique_ptr<MeshRenderer> r(new MeshRenderer);
  r->gl_ = std::make_unique<Gl>();
  Gl& g = *r->gl_;
  const std::string_view fragments[kProgramCount] = {embedded::material_frag, embedded::green_frag,
                                                     embedded::normals_frag,  embedded::ground_frag,
                                                     embedded::bake_frag,     embedded::textured_frag};
  for (int i = 0; i < kProgramCount; ++i) {
    const bool bake = i == kBakeProgram, textured = i == kTexturedProgram;
    const std::string_view vertex = bake       ? embedded::bake_vert
                                    : textured ? embedded::textured_vert
                                               : embedded::rock_vert;
    const GLuint program = link(vertex, fragments[i], bake || i == kMaterialProgram, error);
    if (!program) return nullptr;
    g.programs[i] = Program(program);
  }

  // The material texture: four octaves of the project's noise, one per channel (3.4.3), and the
  // bump height with its analytic gradient (5.1.2). Both tile, both are mip-mapped against the
  // aliasing of fig. 23c.
  const auto start = Clock::now();
  const std::uint64_t seed = 0x6772616e697465ull;  // "granite"
  const std::vector<std::uint8_t> volume = noise_volume_rgba8(seed, noise_size);
  const int bump_size = std::min(noise_size, 64);  // its finest octave has 32 cells: 2 texels each
  const std::vector<float> bump = bump_volume_rgba32f(seed, bump_size);
  r->noise_ms_ = ms_since(start);
  r->noise_size_ = noise_size;
  auto upload = [](GLuint* texture, int size, GLenum internal, GLenum type, const void* data) {
    glGenTextures(1, texture);
    glBindTexture(GL_TEXTURE_3D, *texture);
    glTexImage3D(GL_TEXTURE_3D, 0, static_cast<GLint>(internal), size, size, size, 0, GL_RGBA, type, data);
    glGenerateMipmap(GL_TEXTURE_3D);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
      glTexParameteri(GL_TEXTURE_3D, wrap, GL_REPEAT);
  };
  upload(&g.noise_texture, noise_size, GL_RGBA8, GL_UNSIGNED_BYTE, volume.data());
  upload(&g.bump_texture, bump_size, GL_RGBA16F, GL_FLOAT, bump.data());

  const std::pair<GLuint*, GLuint*> arrays[3] = {
      {&g.vao, &g.vbo}, {&g.ground_vao, &g.ground_vbo}, {&g.textured_vao, &g.textured_vbo}};
  for (const auto& [vao, vbo] : arrays) {
    glGenVertexArrays(1, vao);
    glGenBuffers(1, vbo);
    glBindVertexArray(*vao);
    glBindBuffer(GL_ARRAY_BUFFER, *vbo);
    if (vao == &g.textured_vao)
      set_attributes({3, 3, 4, 2, 3});
    else
      set_attributes({3, 3, 3, 3, 1});
  }
  if (const std::string e = take_gl_errors(); !e.empty()) {
    if (error) *error = "OpenGL error while setting up the renderer: " + e;
    return nullptr;
  }
  return r;
}

MeshRenderer::~MeshRenderer() = default;

// How a preview sees the rock: its bounding sphere about the box centre fits the narrower side
// of the frame with a margin, at any aspect ratio, seen from yaw/pitch through a 30° field of view.
struct MeshRenderer::Frame {
  MeshStats stats;
  Vec3 centre;
  double radius = 1e-6;  // of the bounding sphere about the box centre: tighter than the box's
  glm::mat4 mvp;
  glm::mat3 normal_to_view;
  glm::vec3 world_up;

  Frame(const Mesh& mesh, const PreviewParams& p) : stats(mesh_stats(mesh)), centre((stats.min + stats.max) * 0.5) {
    for (const Vec3& v : mesh.positions) radius = std::max(radius, length(v - centre));
    const double deg = std::numbers::pi / 180, fov = 30 * deg;
    const double aspect = static_cast<double>(p.width) / p.height;
    const double fovy = aspect >= 1 ? fov : 2 * std::atan(std::tan(fov / 2) / aspect);
    const double distance = radius / std::sin(fov / 2) * 1.08;
    const double yaw = p.yaw * deg, pitch = p.pitch * deg;
    const glm::dvec3 c(centre.x, centre.y, centre.z);
    const glm::dvec3 eye =
        c + glm::dvec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw)) * distance;
    const glm::dvec3 up = std::abs(p.pitch) > 89.9 ? glm::dvec3(0, 0, p.pitch > 0 ? -1.0 : 1.0) : glm::dvec3(0, 1, 0);
    const glm::dmat4 view = glm::lookAt(eye, c, up);
    const double reach = p.ground ? 3.6 * radius : 1.1 * radius;  // the ground reaches farther than the rock
    const glm::dmat4 projection =
        glm::perspective(fovy, aspect, std::max(distance - reach, 1e-3 * distance), distance + reach);
    mvp = glm::mat4(projection * view);
    normal_to_view = glm::mat3(view);  // a rotation: its own inverse transpose
    world_up = normal_to_view * glm::vec3(0, 1, 0);
  }
};

Image MeshRenderer::render(const Mesh& mesh, const PreviewParams& p, RenderTiming* timing, std::string* gl_error,
                           const std::vector<float>* cached_occlusion) {
  Gl& g = *gl_;
  take_gl_errors();  // what an earlier frame left is not this frame's failure
  const auto t0 = Clock::now();
  const Frame frame(mesh, p);

  // Each triangle gets its own vertices: position, face normal, vertex normal (the export's,
  // split along the mesh's creases, as a viewer shows the GLB), barycentric, occlusion.
  const CreasedVertices smooth = split_at_creases(mesh);
  const bool lit = p.drawn_material().has_value();
  const bool cached = cached_occlusion && cached_occlusion->size() == mesh.positions.size();
  const std::vector<float> computed = cached ? std::vector<float>{}
                                      : lit  ? vertex_occlusion(mesh)
                                             : std::vector<float>(mesh.positions.size(), 1.f);
  const std::vector<float>& occlusion = cached ? *cached_occlusion : computed;
  std::vector<float> data(mesh.triangles.size() * 3 * kVertexFloats);
  float* out = data.data();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const Vec3 a = mesh.positions[t[0]];
    const Vec3 face = normalize(cross(mesh.positions[t[1]] - a, mesh.positions[t[2]] - a));
    for (int c = 0; c < 3; ++c) {
      const Vec3 v = mesh.positions[t[c]], n = smooth.normals[smooth.corner_vertex[3 * f + c]];
      const float values[kVertexFloats] = {float(v.x),     float(v.y),         float(v.z),         float(face.x),
                                           float(face.y),  float(face.z),      float(n.x),         float(n.y),
                                           float(n.z),     c == 0 ? 1.f : 0.f, c == 1 ? 1.f : 0.f, c == 2 ? 1.f : 0.f,
                                           occlusion[t[c]]};
      std::copy(values, values + kVertexFloats, out);
      out += kVertexFloats;
    }
  }
  glBindVertexArray(g.vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STREAM_DRAW);
  const double upload_ms = ms_since(t0);

  const std::optional<Material> material = p.drawn_material();
  const int kind = material ? kMaterialProgram : p.shader == Shader::green ? kGreenProgram : kNormalsProgram;
  const Program& program = g.programs[kind];
  return draw_frame(frame, p, upload_ms, timing, gl_error, kind, [&] {
    if (material)
      set_material(g.noise_texture, g.bump_texture, program, mesh, *material, p.seed, p.grain, p.bump,
                   fine_relief_of(mean_edge(mesh), p.relief, p.hurst, p.weathering, p.size));
    glBindVertexArray(g.vao);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(mesh.triangles.size() * 3));
  });
}

Image MeshRenderer::render_textured(const Mesh& mesh, const TexturedSurface& surface,
                                    const std::vector<float>& occlusion, const BakeParams& bake_with,
                                    const PreviewParams& p, RenderTiming* timing, std::string* gl_error) {
  Gl& g = *gl_;
  const auto t0 = Clock::now();
  BakeParams with_detail = bake_with;
  with_detail.detail = surface.detail;
  std::string bake_error;
  const BakedMaps maps = bake(mesh, *surface.vb, occlusion, with_detail, nullptr, &bake_error);
  take_gl_errors();
  const Frame frame(mesh, p);

  // The file's vertices, each triangle with its own three for the wire's barycentrics.
  const VertexBuffer& vb = *surface.vb;
  std::vector<float> data(vb.indices.size() * kTexturedFloats);
  float* out = data.data();
  for (std::size_t i = 0; i < vb.indices.size(); ++i) {
    const std::size_t v = vb.indices[i];
    out = std::copy_n(&vb.positions[3 * v], 3, out);
    out = std::copy_n(&vb.normals[3 * v], 3, out);
    out = std::copy_n(&vb.tangents[4 * v], 4, out);
    out = std::copy_n(&vb.uvs[2 * v], 2, out);
    for (std::size_t c = 0; c < 3; ++c) *out++ = i % 3 == c ? 1.f : 0.f;
  }
  glBindVertexArray(g.textured_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.textured_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STREAM_DRAW);
  // The maps as a viewer samples them: mip-mapped, trilinear, base colour decoded from sRGB.
  GLuint textures[3] = {0, 0, 0};
  glGenTextures(3, textures);
  const Image* images[3] = {&maps.base_color, &maps.normal, &maps.orm};
  for (int i = 0; i < 3; ++i) {
    glActiveTexture(GL_TEXTURE0 + i);
    glBindTexture(GL_TEXTURE_2D, textures[i]);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, i == 0 ? GL_SRGB8_ALPHA8 : GL_RGBA8, images[i]->width, images[i]->height, 0, GL_RGBA,
                 GL_UNSIGNED_BYTE, images[i]->rgba.data());
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  const double upload_ms = ms_since(t0);

  const Program& program = g.programs[kTexturedProgram];
  Image image = draw_frame(frame, p, upload_ms, timing, gl_error, kTexturedProgram, [&] {
    glUniform1i(program.base_color_map, 0);
    glUniform1i(program.normal_map, 1);
    glUniform1i(program.orm_map, 2);
    glUniform1f(program.roughness, static_cast<float>(material_look(bake_with.material).roughness));
    glBindVertexArray(g.textured_vao);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vb.indices.size()));
  });
  glDeleteTextures(3, textures);
  glActiveTexture(GL_TEXTURE0);
  if (gl_error && !bake_error.empty()) *gl_error = bake_error + (gl_error->empty() ? "" : ", " + *gl_error);
  return image;
}

Image MeshRenderer::draw_frame(const Frame& frame, const PreviewParams& p, double upload_ms, RenderTiming* timing,
                               std::string* gl_error, int program_kind, const std::function<void()>& draw_rock) {
  Gl& g = *gl_;
  const Program& program = g.programs[program_kind];
  const auto t1 = Clock::now();
  g.resize(p.width, p.height);
  glBindFramebuffer(GL_FRAMEBUFFER, g.msaa_fbo);
  glViewport(0, 0, p.width, p.height);
  glClearColor(p.background.r, p.background.g, p.background.b, p.background.a);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_CULL_FACE);  // closed and outward: back faces are never seen
  glCullFace(GL_BACK);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  const Vec3 light = normalize({-0.45, 0.7, 0.55});
  auto common = [&](const Program& pr) {
    glUseProgram(pr.id);
    glUniformMatrix4fv(pr.model_view_projection, 1, GL_FALSE, glm::value_ptr(frame.mvp));
    glUniformMatrix3fv(pr.normal_to_view, 1, GL_FALSE, glm::value_ptr(frame.normal_to_view));
    glUniform1f(pr.flat_to_phong, static_cast<float>(p.mix));
    glUniform1i(pr.wire, p.wire ? 1 : 0);
    glUniform3f(pr.light_direction, float(light.x), float(light.y), float(light.z));
    glUniform3f(pr.up_direction, frame.world_up.x, frame.world_up.y, frame.world_up.z);
  };
  common(program);
  draw_rock();
  if (p.ground) {  // a square twice the bounding sphere wide, just under the rock, blended over
                   // what is there, behind the rock: a shadow only
    const MeshStats& s = frame.stats;
    const float y = static_cast<float>(s.min.y - 1e-3 * frame.radius), r = static_cast<float>(2.5 * frame.radius);
    const float cx = static_cast<float>(frame.centre.x), cz = static_cast<float>(frame.centre.z);
    const float corners[6][2] = {{-r, -r}, {-r, r}, {r, r}, {-r, -r}, {r, r}, {r, -r}};
    std::vector<float> data;
    for (const auto& q : corners) data.insert(data.end(), {cx + q[0], y, cz + q[1], 0, 1, 0, 0, 1, 0, 0, 0, 0, 1});
    glBindVertexArray(g.ground_vao);
    glBindBuffer(GL_ARRAY_BUFFER, g.ground_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STREAM_DRAW);
    const Program& ground = g.programs[kGroundProgram];
    common(ground);
    glUniform2f(ground.footprint_centre, float(frame.centre.x), float(frame.centre.z));
    glUniform2f(ground.footprint_radii, float(std::max(0.5 * (s.max.x - s.min.x), 1e-6)),
                float(std::max(0.5 * (s.max.z - s.min.z), 1e-6)));
    glDisable(GL_CULL_FACE);
    glDepthMask(GL_FALSE);
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDrawArrays(GL_TRIANGLES, 0, 6);
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
  }

  glBindFramebuffer(GL_READ_FRAMEBUFFER, g.msaa_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g.resolve_fbo);
  glBlitFramebuffer(0, 0, p.width, p.height, 0, 0, p.width, p.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glFinish();  // so the draw is timed as a draw, not as part of the readback
  const auto t2 = Clock::now();

  Image image;
  image.width = p.width;
  image.height = p.height;
  image.rgba.resize(static_cast<std::size_t>(p.width) * p.height * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, g.resolve_fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, p.width, p.height, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  // GL reads bottom-up: the rows swap in place (no second copy of a 16 MB image).
  const std::size_t row = static_cast<std::size_t>(p.width) * 4;
  for (int y = 0; y < p.height / 2; ++y)
    std::swap_ranges(image.rgba.begin() + static_cast<std::ptrdiff_t>(y * row),
                     image.rgba.begin() + static_cast<std::ptrdiff_t>((y + 1) * row),
                     image.rgba.begin() + static_cast<std::ptrdiff_t>((p.height - 1 - y) * row));
  // Framebuffers for more than the gallery's sizes go back at once: a 2048² one holds 144 MB of
  // multisampled buffers, which would otherwise stay with this render thread until a new size.
  if (static_cast<std::size_t>(p.width) * p.height > kKeptFramebufferPixels) g.release_framebuffers();
  const std::string errors = take_gl_errors();
  if (gl_error) *gl_error = errors;
  if (timing) *timing = {upload_ms, std::chrono::duration<double, std::milli>(t2 - t1).count(), ms_since(t2)};
  return image;
}

BakedMaps MeshRenderer::bake(const Mesh& mesh, const VertexBuffer& vb, const std::vector<float>& occlusion,
                             const BakeParams& p, BakeTiming* timing, std::string* gl_error) {
  Gl& g = *gl_;
  take_gl_errors();
  const auto t0 = Clock::now();
  const int n = p.size;
  BakedMaps out;
  // Per vertex: position, normal, tangent (4), uv (2), occlusion.
  constexpr int kFloats = 13;
  const std::size_t count = vb.vertex_count();
  std::vector<float> data(count * kFloats);
  for (std::size_t v = 0; v < count && !vb.uvs.empty(); ++v) {
    float* d = &data[v * kFloats];
    std::copy_n(&vb.positions[3 * v], 3, d);
    std::copy_n(&vb.normals[3 * v], 3, d + 3);
    std::copy_n(&vb.tangents[4 * v], 4, d + 6);
    std::copy_n(&vb.uvs[2 * v], 2, d + 10);
    d[12] = vb.source[v] < occlusion.size() ? occlusion[vb.source[v]] : 1.f;
  }
  GLuint vao = 0, buffers[2] = {0, 0}, fbo = 0, maps[3] = {0, 0, 0};
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(2, buffers);
  glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STREAM_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[1]);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(vb.indices.size() * sizeof(std::uint32_t)),
               vb.indices.data(), GL_STREAM_DRAW);
  set_attributes({3, 3, 4, 2, 1});
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glGenTextures(3, maps);
  for (GLuint i = 0; i < 3; ++i) {
    glBindTexture(GL_TEXTURE_2D, maps[i]);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, n, n, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0 + i, GL_TEXTURE_2D, maps[i], 0);
  }
  const GLenum targets[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
  glDrawBuffers(3, targets);
  const auto t1 = Clock::now();

  glViewport(0, 0, n, n);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);  // charts keep their orientation, but a viewer's v runs the other way
  glDisable(GL_BLEND);
  const Program& program = g.programs[kBakeProgram];
  glUseProgram(program.id);
  // With a finer source its normals are the surface's, and the bump continues below its edge.
  const TexelNormals* detail = p.detail && p.detail->size == n ? p.detail.get() : nullptr;
  set_material(
      g.noise_texture, g.bump_texture, program, mesh, p.material, p.seed, p.grain, p.bump,
      fine_relief_of(detail ? detail->source_edge : mean_edge(mesh), p.relief, p.hurst, p.weathering, p.rock_size));
  GLuint detail_texture = 0;
  glUniform1i(program.has_detail, detail ? 1 : 0);
  glUniform1i(program.detail_normals, 2);  // its own unit even when unused: units 0 and 1 hold 3D textures
  if (detail) {
    glActiveTexture(GL_TEXTURE2);
    glGenTextures(1, &detail_texture);
    glBindTexture(GL_TEXTURE_2D, detail_texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA16_SNORM, n, n, 0, GL_RGBA, GL_SHORT, detail->normal.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  }
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(vb.indices.size()), GL_UNSIGNED_INT, nullptr);
  glFinish();
  const auto t2 = Clock::now();

  Image* images[3] = {&out.base_color, &out.normal, &out.orm};
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  for (int i = 0; i < 3; ++i) {
    images[i]->width = images[i]->height = n;
    images[i]->rgba.resize(static_cast<std::size_t>(n) * n * 4);
    glReadBuffer(targets[i]);
    glReadPixels(0, 0, n, n, GL_RGBA, GL_UNSIGNED_BYTE, images[i]->rgba.data());
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glDeleteFramebuffers(1, &fbo);
  glDeleteTextures(3, maps);
  if (detail_texture) glDeleteTextures(1, &detail_texture);
  glActiveTexture(GL_TEXTURE0);
  glDeleteBuffers(2, buffers);
  glDeleteVertexArrays(1, &vao);  // render() binds its own again
  const std::string errors = take_gl_errors();
  if (gl_error) *gl_error = errors;
  const auto t3 = Clock::now();

  out.covered.resize(static_cast<std::size_t>(n) * n);
  for (std::size_t i = 0; i < out.covered.size(); ++i) out.covered[i] = out.base_color.rgba[4 * i + 3] != 0;
  dilate({&out.base_color, &out.normal, &out.orm}, out.covered, n);
  if (timing) {
    timing->upload_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    timing->draw_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
    timing->readback_ms = std::chrono::duration<double, std::milli>(t3 - t2).count();
    timing->dilate_ms = ms_since(t3);
  }
  return out;
}

}  // namespace rock::render
