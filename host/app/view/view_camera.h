// view_camera.h: how raytree view moves the scene's camera (a CameraSpec, which render_camera turns into the
// device camera): a turntable orbit around look_at about the scene's up, pan, dolly, zoom and WASD flight, and the
// camera as the JSON "camera" block of a scene file. Every move returns a new spec with look_at distinct from
// position and up not parallel to the view, so the scene loader accepts its JSON block unchanged.
#pragma once

#include <string>

#include "scene/scene.h"

namespace raytree {

// The spec with the default camera's framing resolved for a width x height image (make_camera's position), so
// that moving it moves the image: frame_half_extent becomes 0 and make_camera gives the same origin.
CameraSpec explicit_camera(const CameraSpec& spec, int width, int height);

// Turns position around look_at by yaw (about up) and pitch (about the camera's right axis), in radians; the
// pitch stops 1 degree short of up and of its opposite.
CameraSpec orbit(const CameraSpec& c, float yaw, float pitch);

// Moves position and look_at together by `right` and `up` along the camera's right and up axes, in world units.
CameraSpec pan(const CameraSpec& c, float right, float up);

// Multiplies the distance from position to look_at by `factor` (> 0), along the view direction.
CameraSpec dolly(const CameraSpec& c, float factor);

// Multiplies the tangent of the half field of view by `factor`, kept within 1 and 170 degrees.
CameraSpec zoom(const CameraSpec& c, float factor);

// Moves position and look_at together by `forward` along the view direction, `right` along the right axis and
// `up` along the scene's up, in world units.
CameraSpec fly(const CameraSpec& c, float forward, float right, float up);

// The world-space size of one pixel at look_at's distance, for an image `height` pixels tall (pan by the mouse).
float pixel_size_at_pivot(const CameraSpec& c, int height);

// "camera": {"position": [...], "look_at": [...], "up": [...], "fov": F, "width": W, "height": H}, the numbers
// printed so that they read back as the same floats (9 significant digits). Positions are in world coordinates:
// the spec's (in the working frame of the scene's origin, Scene::origin) plus `origin`, in double, printed to 17
// digits for a moved scene, so that the block read back into the scene gives the same camera.
std::string camera_json(const CameraSpec& c, int width, int height, const glm::dvec3& origin = glm::dvec3(0.0));

}  // namespace raytree
