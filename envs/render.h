// Offscreen pictures of a MuJoCo env, so a user can look at what the agent
// does: MuJoCo 2.2.2's own OpenGL renderer (mjr_*) drawing into its offscreen
// buffer, on an EGL context from Mesa's surfaceless platform, which needs no
// display, X server or GPU (Debian: libegl-mesa0, libgl1-mesa-dri). Frames are
// written as PNG with libpng.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "envs/mujoco_support.h"

namespace m3po::envs {

// Any failure to set up or use the renderer; what() names the call that failed.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The picture: its size and a camera that follows the robot from the side.
struct RenderSettings {
  int width = 640;           // Pixels, >= 1.
  int height = 480;          // Pixels, >= 1.
  double distance = 4.0;     // Metres from the tracked body.
  double elevation = -20.0;  // Degrees (negative: looking down).
  double azimuth = 90.0;     // Degrees; 90 looks along +y, so +x runs to the right.
  std::string track_body = "torso";  // The body the camera follows.

  // Throws std::invalid_argument naming the field.
  void Validate() const;
};

// Draws frames of one model. Makes its own EGL context (current on the
// constructing thread, which must also call Render); not copyable. Throws
// RenderError when no context can be made, e.g. without Mesa's EGL.
class OffscreenRenderer {
 public:
  OffscreenRenderer(const mjModel& m, const RenderSettings& settings);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // The positions d.qpos of the model m the renderer was made for (m's
  // colours and geom sizes may have changed since, e.g. a crippled leg); the
  // kinematics are recomputed on a scratch mjData, so d may hold the one-step
  // stale positions mj_step leaves. rgb receives height x width x 3 bytes,
  // top row first.
  void Render(const mjModel& m, const mjData& d, std::vector<std::uint8_t>& rgb);

 private:
  struct Gl;  // The EGL display and context.
  RenderSettings settings_;
  std::unique_ptr<Gl> gl_;
  DataPtr scratch_;  // Where Render recomputes the positions it draws.
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  std::vector<std::uint8_t> bottom_up_;  // (height x width x 3) as OpenGL reads it.
};

// Writes an 8-bit RGB image (height x width x 3 bytes, top row first) as PNG.
// Throws RenderError naming the path on failure.
void WritePng(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb);

}  // namespace m3po::envs
