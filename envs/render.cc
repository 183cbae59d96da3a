#include "envs/render.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

namespace m3po::envs {
namespace {

// Mesa's EGL and llvmpipe keep a few allocations until the process ends,
// which LeakSanitizer reports from code it cannot symbolise; the calls into
// the driver are made with leak detection paused (sanitizer builds only).
struct DriverAllocations {
  DriverAllocations() { Pause(true); }
  ~DriverAllocations() { Pause(false); }
  static void Pause(bool pause) {
#if defined(__SANITIZE_ADDRESS__)
    pause ? __lsan_disable() : __lsan_enable();
#else
    (void)pause;
#endif
  }
};

std::string EglError(const char* call) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s failed (EGL error 0x%04x)", call, static_cast<unsigned>(eglGetError()));
  return buf;
}

}  // namespace

struct OffscreenRenderer::Gl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;

  Gl() {
    const auto get_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (!get_display) throw RenderError("offscreen rendering: EGL has no eglGetPlatformDisplayEXT");
    display = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (display == EGL_NO_DISPLAY) {
      throw RenderError("offscreen rendering needs Mesa's surfaceless EGL (libegl-mesa0): " +
                        EglError("eglGetPlatformDisplayEXT"));
    }
    if (!eglInitialize(display, nullptr, nullptr)) throw RenderError(EglError("eglInitialize"));
    // Surfaceless offers no window configs, so the default EGL_WINDOW_BIT would match none.
    const EGLint attributes[] = {EGL_RED_SIZE,     8,  EGL_GREEN_SIZE,   8, EGL_BLUE_SIZE,       8,
                                 EGL_ALPHA_SIZE,   8,  EGL_DEPTH_SIZE,   24, EGL_STENCIL_SIZE,   8,
                                 EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config;
    EGLint configs = 0;
    if (!eglChooseConfig(display, attributes, &config, 1, &configs) || configs < 1) {
      Release();
      throw RenderError(EglError("eglChooseConfig (RGBA8, depth 24, stencil 8, pbuffer, OpenGL)"));
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      Release();
      throw RenderError(EglError("eglBindAPI(EGL_OPENGL_API)"));
    }
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
    // No surface: MuJoCo draws into its own offscreen framebuffer object.
    if (context == EGL_NO_CONTEXT || !eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
      const std::string error = EglError(context == EGL_NO_CONTEXT ? "eglCreateContext" : "eglMakeCurrent");
      Release();
      throw RenderError(error);
    }
  }
  ~Gl() { Release(); }

  void Release() {
    if (display == EGL_NO_DISPLAY) return;
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
    eglTerminate(display);
    eglReleaseThread();
    display = EGL_NO_DISPLAY;
    context = EGL_NO_CONTEXT;
  }
};

void RenderSettings::Validate() const {
  const auto require = [](bool ok, const char* name, const std::string& range, double value) {
    if (!ok) {
      throw std::invalid_argument(std::string("RenderSettings.") + name + " must be " + range + " (got " +
                                  std::to_string(value) + ")");
    }
  };
  require(width >= 1 && width <= 8192, "width", "in [1, 8192]", width);
  require(height >= 1 && height <= 8192, "height", "in [1, 8192]", height);
  require(distance > 0 && std::isfinite(distance), "distance", "> 0", distance);
  require(std::isfinite(elevation), "elevation", "finite", elevation);
  require(std::isfinite(azimuth), "azimuth", "finite", azimuth);
}

OffscreenRenderer::OffscreenRenderer(const mjModel& m, const RenderSettings& settings) : settings_(settings) {
  settings_.Validate();
  InstallMujocoHandlers();
  const int body = mj_name2id(&m, mjOBJ_BODY, settings_.track_body.c_str());
  if (body < 0) throw std::invalid_argument("RenderSettings.track_body: no body named '" + settings_.track_body + "'");
  mjv_defaultScene(&scene_);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);
  camera_.type = mjCAMERA_TRACKING;
  camera_.trackbodyid = body;
  camera_.distance = settings_.distance;
  camera_.elevation = settings_.elevation;
  camera_.azimuth = settings_.azimuth;
  scratch_ = MakeData(&m);
  DriverAllocations paused;
  gl_ = std::make_unique<Gl>();
  // The offscreen buffer's size is a model setting: a copy carries the picture's.
  ModelPtr sized(mj_copyModel(nullptr, &m));
  sized->vis.global.offwidth = settings_.width;
  sized->vis.global.offheight = settings_.height;
  mjv_makeScene(sized.get(), &scene_, 2000);
  mjr_makeContext(sized.get(), &context_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN || context_.offWidth < settings_.width ||
      context_.offHeight < settings_.height) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    throw RenderError("mjr_makeContext gave no " + std::to_string(settings_.width) + " x " +
                      std::to_string(settings_.height) + " offscreen buffer");
  }
  bottom_up_.resize(3 * static_cast<size_t>(settings_.width) * settings_.height);
}

OffscreenRenderer::~OffscreenRenderer() {
  DriverAllocations paused;
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
  gl_.reset();
}

void OffscreenRenderer::Render(const mjModel& m, const mjData& d, std::vector<std::uint8_t>& rgb) {
  const mjrRect viewport = {0, 0, settings_.width, settings_.height};
  std::copy_n(d.qpos, m.nq, scratch_->qpos);
  mj_kinematics(&m, scratch_.get());
  mj_comPos(&m, scratch_.get());  // subtree_com: where the tracking camera looks.
  mj_camlight(&m, scratch_.get());
  {
    DriverAllocations paused;
    mjv_updateScene(&m, scratch_.get(), &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
    mjr_render(viewport, &scene_, &context_);
    mjr_readPixels(bottom_up_.data(), nullptr, viewport, &context_);
  }
  const size_t row = 3 * static_cast<size_t>(settings_.width);
  rgb.resize(bottom_up_.size());
  for (int y = 0; y < settings_.height; ++y) {
    std::copy_n(bottom_up_.begin() + (settings_.height - 1 - y) * row, row, rgb.begin() + y * row);
  }
}

void WritePng(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb) {
  if (width < 1 || height < 1 || rgb.size() != 3 * static_cast<size_t>(width) * height) {
    throw std::invalid_argument("WritePng: rgb must hold width x height x 3 bytes");
  }
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&image, path.c_str(), 0, rgb.data(), 0, nullptr)) {
    const std::string message = image.message;
    png_image_free(&image);
    throw RenderError("cannot write PNG '" + path + "': " + message);
  }
}

}  // namespace m3po::envs
