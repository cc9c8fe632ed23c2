#include "dlc_sim/filmstrip.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include "dlc_cli/atomic_file.hpp"
#include "dlc_types/constants.hpp"

namespace dlc::sim {
namespace {

// A headless OpenGL context: Mesa's surfaceless EGL platform needs no display or window.
class EglContext {
 public:
  EglContext() {
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    display_ = get_platform_display ? get_platform_display(EGL_PLATFORM_SURFACELESS_MESA,
                                                           EGL_DEFAULT_DISPLAY, nullptr)
                                    : eglGetDisplay(EGL_DEFAULT_DISPLAY);
    if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, nullptr, nullptr))
      throw std::runtime_error("EGL: no display for offscreen rendering");
    // EGL_SURFACE_TYPE defaults to windows, which a surfaceless display has none of.
    const EGLint attribs[] = {EGL_SURFACE_TYPE,
                              EGL_PBUFFER_BIT,
                              EGL_RED_SIZE,
                              8,
                              EGL_GREEN_SIZE,
                              8,
                              EGL_BLUE_SIZE,
                              8,
                              EGL_DEPTH_SIZE,
                              24,
                              EGL_RENDERABLE_TYPE,
                              EGL_OPENGL_BIT,
                              EGL_NONE};
    EGLConfig config;
    EGLint n = 0;
    if (!eglChooseConfig(display_, attribs, &config, 1, &n) || n < 1)
      throw std::runtime_error("EGL: no suitable config");
    if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error("EGL: cannot bind OpenGL");
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, nullptr);
    if (context_ == EGL_NO_CONTEXT) throw std::runtime_error("EGL: cannot create a context");
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
      throw std::runtime_error("EGL: cannot make the context current");
  }
  ~EglContext() {
    eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
    eglTerminate(display_);
  }

 private:
  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
};

// libpng's write callback: appends the encoded bytes to the std::string behind the io pointer.
void append_png_bytes(png_structp png, png_bytep data, png_size_t size) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  try {
    out->append(reinterpret_cast<const char*>(data), size);
  } catch (const std::exception&) {
    png_error(png, "out of memory");  // no C++ exception through libpng's C frames
  }
}

// The PNG encoded in memory, then written with the project's atomic write.
void write_png(const std::string& path, const std::vector<unsigned char>& rgb, int width,
               int height) {
  std::string bytes;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error("PNG encoding failed for " + path);
  }
  png_set_write_fn(png, &bytes, append_png_bytes, nullptr);
  png_set_IHDR(png, info, width, height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y)
    png_write_row(png, const_cast<unsigned char*>(&rgb[static_cast<std::size_t>(y) * width * 3]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  cli::write_file_atomically(path, bytes);
}

}  // namespace

void write_filmstrip(const mjModel* m, const std::vector<Snapshot>& snapshots,
                     const std::string& path, int w, int h, const FilmstripView& view) {
  if (snapshots.empty()) throw std::runtime_error("filmstrip: no snapshots");
  EglContext egl;
  mjvScene scn;
  mjvCamera cam;
  mjvOption opt;
  mjrContext con;
  mjv_defaultScene(&scn);
  mjv_defaultCamera(&cam);
  mjv_defaultOption(&opt);
  mjr_defaultContext(&con);
  mjv_makeScene(m, &scn, 2000);
  mjr_makeContext(m, &con, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &con);
  if (con.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&con);
    mjv_freeScene(&scn);
    throw std::runtime_error("filmstrip: offscreen buffer not available");
  }
  std::unique_ptr<mjData, void (*)(mjData*)> d(mj_makeData(m), mj_deleteData);
  // One fixed side view covering the whole jump, so the snapshots show the travel: u runs along
  // the jump plane's direction, v across it.
  const double eu[2] = {std::cos(view.heading), std::sin(view.heading)};
  const double ev[2] = {-eu[1], eu[0]};
  double umin = 1e9, umax = -1e9, zmin = view.ground, zmax = view.ground, vsum = 0;
  auto extend = [&](const double* p) {
    const double u = p[0] * eu[0] + p[1] * eu[1];
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    zmin = std::min(zmin, p[2]);
    zmax = std::max(zmax, p[2]);
  };
  for (const Snapshot& s : snapshots) {
    extend(s.qpos.data());
    vsum += s.qpos[0] * ev[0] + s.qpos[1] * ev[1];
  }
  const double base_span = umax - umin;
  for (const auto& p : view.keep_in_view) extend(p.data());
  const double uc = 0.5 * (umin + umax), vc = vsum / static_cast<double>(snapshots.size());
  const double zc = std::max(view.ground + 0.3, 0.5 * (zmin + zmax) + 0.05);
  const double tan_half = std::tan(0.5 * m->vis.global.fovy * types::kPi / 180);
  const double aspect = static_cast<double>(w) / h;
  cam.type = mjCAMERA_FREE;
  cam.lookat[0] = uc * eu[0] + vc * ev[0];
  cam.lookat[1] = uc * eu[1] + vc * ev[1];
  cam.lookat[2] = zc;
  cam.distance =
      std::max({1.6 + 0.6 * base_span, (0.5 * (umax - umin) + 0.35) / (tan_half * aspect),
                (std::max(zmax - zc, zc - zmin) + 0.25) / tan_half});
  cam.azimuth = 90 + view.heading * 180 / types::kPi;
  cam.elevation = -8;

  const int n = static_cast<int>(snapshots.size());
  std::vector<unsigned char> strip(static_cast<std::size_t>(w) * n * h * 3);
  std::vector<unsigned char> frame(static_cast<std::size_t>(w) * h * 3);
  const mjrRect viewport{0, 0, w, h};
  for (int i = 0; i < n; ++i) {
    std::copy(snapshots[i].qpos.begin(), snapshots[i].qpos.end(), d->qpos);
    mj_forward(m, d.get());
    mjv_updateScene(m, d.get(), &opt, nullptr, &cam, mjCAT_ALL, &scn);
    if (view.target && scn.ngeom + 2 <= scn.maxgeom) {
      // The target: a green disc on the landing ground and a ball where the trunk should be.
      const auto& p = *view.target;
      const mjtNum disc_size[3] = {0.09, 0.002, 0}, ball_size[3] = {0.025, 0, 0};
      const mjtNum disc_pos[3] = {p[0], p[1], view.target_ground + 0.003};
      const mjtNum ball_pos[3] = {p[0], p[1], p[2]};
      const float green[4] = {0.1f, 0.75f, 0.2f, 0.55f}, ball[4] = {0.1f, 0.75f, 0.2f, 0.9f};
      mjv_initGeom(&scn.geoms[scn.ngeom++], mjGEOM_CYLINDER, disc_size, disc_pos, nullptr, green);
      mjv_initGeom(&scn.geoms[scn.ngeom++], mjGEOM_SPHERE, ball_size, ball_pos, nullptr, ball);
    }
    mjr_render(viewport, &scn, &con);
    char label[32];
    std::snprintf(label, sizeof label, "t = %.2f s", snapshots[i].t);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, label, nullptr, &con);
    mjr_readPixels(frame.data(), nullptr, viewport, &con);
    // OpenGL rows run bottom-up.
    for (int y = 0; y < h; ++y)
      std::memcpy(
          &strip[(static_cast<std::size_t>(y) * n * w + static_cast<std::size_t>(i) * w) * 3],
          &frame[static_cast<std::size_t>(h - 1 - y) * w * 3], static_cast<std::size_t>(w) * 3);
  }
  mjr_freeContext(&con);
  mjv_freeScene(&scn);
  write_png(path, strip, w * n, h);
}

}  // namespace dlc::sim
