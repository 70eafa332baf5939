// Offscreen rendering of a rock with the thesis shaders (section 3.4) on OpenGL 3.3 core.
#include "rock/render/mesh_renderer.hpp"

#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <numbers>

#include "rock/noise.hpp"
#include "rock/normals.hpp"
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

GLuint link(std::string_view fragment_body, std::string* error) {
  const std::string header = "#version 330 core\n";
  const GLuint vs = compile(GL_VERTEX_SHADER, std::string(embedded::rock_vert), error);
  const GLuint fs =
      compile(GL_FRAGMENT_SHADER, header + std::string(embedded::lighting_glsl) + std::string(fragment_body), error);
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
  GLint model_view_projection = -1, normal_to_view = -1, flat_to_phong = -1, size = -1, grain = -1, wire = -1,
        light_direction = -1, noise_volume = -1;

  explicit Program(GLuint program) : id(program) {
    model_view_projection = glGetUniformLocation(id, "model_view_projection");
    normal_to_view = glGetUniformLocation(id, "normal_to_view");
    flat_to_phong = glGetUniformLocation(id, "flat_to_phong");
    size = glGetUniformLocation(id, "size");
    grain = glGetUniformLocation(id, "grain");
    wire = glGetUniformLocation(id, "wire");
    light_direction = glGetUniformLocation(id, "light_direction");
    noise_volume = glGetUniformLocation(id, "noise_volume");
  }
  Program() = default;
};

}  // namespace

struct MeshRenderer::Gl {
  Program programs[3];  // by Shader
  GLuint noise_texture = 0;
  GLuint vao = 0, vbo = 0;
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
    glDeleteBuffers(1, &vbo);
    glDeleteVertexArrays(1, &vao);
    release_framebuffers();
  }

  void release_framebuffers() {
    if (!msaa_fbo) return;
    glDeleteFramebuffers(1, &msaa_fbo);
    glDeleteFramebuffers(1, &resolve_fbo);
    const GLuint renderbuffers[3] = {msaa_color, msaa_depth, resolve_color};
    glDeleteRenderbuffers(3, renderbuffers);
    msaa_fbo = 0;
  }
};

std::unique_ptr<MeshRenderer> MeshRenderer::create(std::string* error, int noise_size) {
  std::unique_ptr<MeshRenderer> r(new MeshRenderer);
  r->gl_ = std::make_unique<Gl>();
  Gl& g = *r->gl_;
  const std::string_view fragments[3] = {embedded::granite_frag, embedded::green_frag, embedded::normals_frag};
  for (int i = 0; i < 3; ++i) {
    const GLuint program = link(fragments[i], error);
    if (!program) return nullptr;
    g.programs[i] = Program(program);
  }

  // The granite texture: four octaves of the project's noise, one per channel (3.4.3).
  const auto start = Clock::now();
  const std::vector<std::uint8_t> volume = noise_volume_rgba8(0x6772616e697465ull /* "granite" */, noise_size);
  r->noise_ms_ = ms_since(start);
  r->noise_size_ = noise_size;
  glGenTextures(1, &g.noise_texture);
  glBindTexture(GL_TEXTURE_3D, g.noise_texture);
  glTexImage3D(GL_TEXTURE_3D, 0, GL_RGBA8, noise_size, noise_size, noise_size, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               volume.data());
  glGenerateMipmap(GL_TEXTURE_3D);  // mipmaps against the aliasing of fig. 23c
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
    glTexParameteri(GL_TEXTURE_3D, wrap, GL_REPEAT);

  glGenVertexArrays(1, &g.vao);
  glGenBuffers(1, &g.vbo);
  glBindVertexArray(g.vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  for (GLuint a = 0; a < 4; ++a) {
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(a, 3, GL_FLOAT, GL_FALSE, 12 * sizeof(float), reinterpret_cast<void*>(a * 3 * sizeof(float)));
  }
  if (const std::string e = take_gl_errors(); !e.empty()) {
    if (error) *error = "OpenGL error while setting up the renderer: " + e;
    return nullptr;
  }
  return r;
}

MeshRenderer::~MeshRenderer() = default;

Image MeshRenderer::render(const Mesh& mesh, const PreviewParams& p, RenderTiming* timing, std::string* gl_error) {
  Gl& g = *gl_;
  take_gl_errors();  // what an earlier frame left is not this frame's failure
  const auto t0 = Clock::now();
  // Each triangle gets its own vertices: position, face normal, vertex normal, barycentric.
  // The vertex normal is the export's: split along the mesh's creases, as a viewer shows the GLB.
  const CreasedVertices smooth = split_at_creases(mesh);
  std::vector<float> data(mesh.triangles.size() * 36);
  float* out = data.data();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Triangle& t = mesh.triangles[f];
    const Vec3 a = mesh.positions[t[0]];
    const Vec3 face = normalize(cross(mesh.positions[t[1]] - a, mesh.positions[t[2]] - a));
    for (int c = 0; c < 3; ++c) {
      const Vec3 v = mesh.positions[t[c]], n = smooth.normals[smooth.corner_vertex[3 * f + c]];
      const float values[12] = {float(v.x),    float(v.y),         float(v.z),         float(face.x),
                                float(face.y), float(face.z),      float(n.x),         float(n.y),
                                float(n.z),    c == 0 ? 1.f : 0.f, c == 1 ? 1.f : 0.f, c == 2 ? 1.f : 0.f};
      std::copy(values, values + 12, out);
      out += 12;
    }
  }
  glBindVertexArray(g.vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STREAM_DRAW);
  const auto t1 = Clock::now();

  // Camera: frame the bounding sphere of the box from yaw/pitch with a 30° field of view.
  const MeshStats s = mesh_stats(mesh);
  const Vec3 centre = (s.min + s.max) * 0.5;
  double radius = 1e-6;  // of the bounding sphere about the box centre: tighter than the box's
  for (const Vec3& v : mesh.positions) radius = std::max(radius, length(v - centre));
  const double deg = std::numbers::pi / 180, fov = 30 * deg;
  const double aspect = static_cast<double>(p.width) / p.height;
  const double fovy = aspect >= 1 ? fov : 2 * std::atan(std::tan(fov / 2) / aspect);
  const double distance = radius / std::sin(fov / 2) * 1.04;
  const double yaw = p.yaw * deg, pitch = p.pitch * deg;
  const glm::dvec3 c(centre.x, centre.y, centre.z);
  const glm::dvec3 eye =
      c + glm::dvec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw)) * distance;
  const glm::dvec3 up = std::abs(p.pitch) > 89.9 ? glm::dvec3(0, 0, p.pitch > 0 ? -1.0 : 1.0) : glm::dvec3(0, 1, 0);
  const glm::dmat4 view = glm::lookAt(eye, c, up);
  const glm::dmat4 projection =
      glm::perspective(fovy, aspect, std::max(distance - 1.1 * radius, 1e-3 * distance), distance + 1.1 * radius);
  const glm::mat4 mvp(projection * view);
  const glm::mat3 normal_to_view(view);  // a rotation: its own inverse transpose

  g.resize(p.width, p.height);
  glBindFramebuffer(GL_FRAMEBUFFER, g.msaa_fbo);
  glViewport(0, 0, p.width, p.height);
  glClearColor(p.background.r, p.background.g, p.background.b, p.background.a);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_CULL_FACE);  // closed and outward: back faces are never seen
  glCullFace(GL_BACK);
  const Program& program = g.programs[static_cast<int>(p.shader)];
  glUseProgram(program.id);
  glUniformMatrix4fv(program.model_view_projection, 1, GL_FALSE, glm::value_ptr(mvp));
  glUniformMatrix3fv(program.normal_to_view, 1, GL_FALSE, glm::value_ptr(normal_to_view));
  glUniform1f(program.flat_to_phong, static_cast<float>(p.mix));
  glUniform1f(program.size,
              static_cast<float>(std::max({s.max.x - s.min.x, s.max.y - s.min.y, s.max.z - s.min.z, 1e-6})));
  glUniform1f(program.grain, static_cast<float>(p.grain));
  glUniform1i(program.wire, p.wire ? 1 : 0);
  const Vec3 light = normalize({-0.45, 0.7, 0.55});
  glUniform3f(program.light_direction, float(light.x), float(light.y), float(light.z));
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_3D, g.noise_texture);
  glUniform1i(program.noise_volume, 0);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(mesh.triangles.size() * 3));

  glBindFramebuffer(GL_READ_FRAMEBUFFER, g.msaa_fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, g.resolve_fbo);
  glBlitFramebuffer(0, 0, p.width, p.height, 0, 0, p.width, p.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glFinish();  // so the draw is timed as a draw, not as part of the readback
  const auto t2 = Clock::now();

  Image image;
  image.width = p.width;
  image.height = p.height;
  std::vector<std::uint8_t> bottom_up(static_cast<std::size_t>(p.width) * p.height * 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, g.resolve_fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, p.width, p.height, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  image.rgba.resize(bottom_up.size());
  const std::size_t row = static_cast<std::size_t>(p.width) * 4;
  for (int y = 0; y < p.height; ++y)
    std::copy_n(bottom_up.data() + (p.height - 1 - y) * row, row, image.rgba.data() + y * row);
  const std::string errors = take_gl_errors();
  if (gl_error) *gl_error = errors;
  if (timing)
    *timing = {std::chrono::duration<double, std::milli>(t1 - t0).count(),
               std::chrono::duration<double, std::milli>(t2 - t1).count(), ms_since(t2)};
  return image;
}

}  // namespace rock::render
