#pragma once
// A self-contained HTML page that shows a scene in 3D (three.js, bundled into the voxprm binary
// at build time): the world, the robot moving along the path (play, pause, scrub, speed),
// toggles for every point set, line set, the path, start and goal, and an orbit camera. The page
// loads nothing from the network (its Content-Security-Policy forbids it).
#include <filesystem>
#include <string>

#include "voxprm/scene/scene.h"

namespace voxprm {

struct ViewerOptions {
  /// Seconds the robot takes for the whole path at speed 1.
  double duration_s{10.0};
  /// Robot copies drawn along the path as faint "ghosts" (0 = none).
  std::size_t ghost_poses{0};
};

/// True when this voxprm was built with the viewer bundle (node and npm found at build time).
[[nodiscard]] bool htmlViewerAvailable();

/// The page as text. The scene goes into a `<script type="application/json">` element: meshes
/// and point/line sets as base64 little-endian float32/uint32/uint8 arrays, the path with the
/// normalised arc length of each waypoint (pathParameters). In the page, `window.voxprmViewer`
/// exposes { ready, objectCount, objects, setTime(u), time(), play(), pause(), setSpeed(s),
/// visible(name), setVisible(name, on), zoom(f), robotScreenBox(), render() } for scripts and
/// tests.
/// @pre checkScene(scene) holds (it is called).
/// @throws InputError "voxprm was built without the web viewer (npm not found at build time)"
///         when htmlViewerAvailable() is false; InputError when duration_s is not in (0, 1e6].
[[nodiscard]] std::string htmlViewerPage(const Scene& scene, const ViewerOptions& options = {});

/// Writes htmlViewerPage atomically. @throws as htmlViewerPage, or InputError when the file
/// cannot be written.
void writeHtmlViewer(const std::filesystem::path& file, const Scene& scene,
                     const ViewerOptions& options = {});

}  // namespace voxprm
