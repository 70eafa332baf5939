// rock/render/gl_context.hpp — a headless OpenGL 3.3 core context through EGL, no window system.
//
// Tries the device platform (EGL_EXT_platform_device: NVIDIA and other GPUs without a display),
// then Mesa's surfaceless platform (EGL_MESA_platform_surfaceless: llvmpipe on machines without
// a GPU), then the default display. Rendering goes to framebuffer objects, so no EGL surface is
// made at all (EGL_KHR_surfaceless_context). Failure is a value with the reason, never an abort.
#pragma once

#include <memory>
#include <string>

namespace rock::render {

class GlContext {
 public:
  // A context current on the calling thread, or nullptr with *error saying why.
  static std::unique_ptr<GlContext> create(std::string* error);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;

  const std::string& platform() const { return platform_; }  // "device", "surfaceless" or "default"
  const std::string& vendor() const { return vendor_; }
  const std::string& renderer() const { return renderer_; }  // e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  const std::string& version() const { return version_; }

 private:
  GlContext() = default;
  void* display_ = nullptr;
  void* context_ = nullptr;
  std::string platform_, vendor_, renderer_, version_;
};

}  // namespace rock::render
