#include "rock/render/gl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <cstdlib>
#include <cstring>
#include <mutex>
#include <vector>

namespace rock::render {
namespace {

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

// Initialises `display` and makes a 3.3 core context current on it.
bool make_context(EGLDisplay display, EGLContext* out) {
  EGLint major = 0, minor = 0;
  if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor)) return false;
  // Failures never eglTerminate: displays are shared by every context of the process (EGL
  // does not count references), and another render thread may be using this one.
  if (!eglBindAPI(EGL_OPENGL_API)) return false;
  const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  eglChooseConfig(display, config_attributes, &config, 1, &count);
  const EGLint context_attributes[] = {
      EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext context =
      eglCreateContext(display, count > 0 ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, context_attributes);
  if (context == EGL_NO_CONTEXT || !eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
    return false;
  }
  *out = context;
  return true;
}

// llvmpipe compiles shaders for the CPU it runs on: with FMA and AVX2 on one machine, without on
// another, and a texel's last bit (so a baked map's or a preview's bytes) follows. Mesa's own
// override pins it to SSE4.1 (no FMA, four lanes), which every x86-64 machine of the last
// decade has, so replicas on different CPUs bake the same bytes. Mesa reads it once, when the
// driver loads: before the first display. A value set by the user wins ("native", or any value
// Mesa does not know, keeps the CPU's own instructions). A GPU driver ignores it.
void pin_llvmpipe_arithmetic() {
#if defined(__x86_64__) || defined(__i386__)
  static std::once_flag once;
  std::call_once(once, [] { setenv("GALLIUM_OVERRIDE_CPU_CAPS", "sse4.1", 0); });
#endif
}

}  // namespace

std::unique_ptr<GlContext> GlContext::create(std::string* error) {
  pin_llvmpipe_arithmetic();
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  std::unique_ptr<GlContext> ctx(new GlContext);
  EGLContext context = EGL_NO_CONTEXT;
  EGLDisplay display = EGL_NO_DISPLAY;

  if (get_platform_display && has_extension(client, "EGL_EXT_platform_device")) {
    auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    auto query_device_string =
        reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
    EGLint n = 0;
    if (query_devices && query_devices(0, nullptr, &n) && n > 0) {
      std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(n));
      query_devices(n, devices.data(), &n);
      for (EGLDeviceEXT device : devices) {
        // Mesa lists its software device too; leave llvmpipe to the surfaceless platform below.
        const char* exts = query_device_string ? query_device_string(device, EGL_EXTENSIONS) : nullptr;
        if (has_extension(exts, "EGL_MESA_device_software")) continue;
        display = get_platform_display(EGL_PLATFORM_DEVICE_EXT, device, nullptr);
        if (make_context(display, &context)) {
          ctx->platform_ = "device";
          break;
        }
      }
    }
  }
  if (context == EGL_NO_CONTEXT && get_platform_display && has_extension(client, "EGL_MESA_platform_surfaceless")) {
    display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (make_context(display, &context)) ctx->platform_ = "surfaceless";
  }
  if (context == EGL_NO_CONTEXT) {
    display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (make_context(display, &context)) ctx->platform_ = "default";
  }
  if (context == EGL_NO_CONTEXT) {
    if (error)
      *error = "no EGL platform gave an OpenGL 3.3 core context (EGL error 0x" + std::to_string(eglGetError()) + ")";
    return nullptr;
  }
  ctx->display_ = display;
  ctx->context_ = context;
  auto str = [](GLenum name) {
    const auto* s = reinterpret_cast<const char*>(glGetString(name));
    return std::string(s ? s : "");
  };
  ctx->vendor_ = str(GL_VENDOR);
  ctx->renderer_ = str(GL_RENDERER);
  ctx->version_ = str(GL_VERSION);
  return ctx;
}

GlContext::~GlContext() {
  if (!display_) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  eglReleaseThread();
}

}  // namespace rock::render
