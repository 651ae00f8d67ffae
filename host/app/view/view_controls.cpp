// view_controls.cpp: see view_controls.h.
#include "app/view/view_controls.h"

#include <cmath>
#include <filesystem>

#include "app/view/display.h"
#include "app/view/view_camera.h"
#include "render/image_io.h"

namespace raytree {
namespace {

constexpr float kPi = 3.14159265358979f;

// The next square of samples above (up) or below spp, within 1 .. kMaxSpp.
int next_square(int spp, bool up) {
  int n = int(std::lround(std::sqrt(double(spp))));
  n = std::clamp(n + (up ? 1 : -1), 1, int(std::lround(std::sqrt(double(kMaxSpp)))));
  return n * n;
}

}  // namespace

ViewControls::ViewControls(ViewerCore& core, ViewUiOptions options)
    : core_(core), options_(std::move(options)), home_(core.camera()) {}

const char* ViewControls::key_help() {
  return "raytree view keys:\n"
         "  left drag          orbit around the look-at point      right/middle drag, Shift+left drag: pan\n"
         "  wheel              dolly toward or away from it        Shift+wheel, z / x: zoom in / out\n"
         "  left click         pick: print what is under the pixel and outline it   p: pick the centre\n"
         "  w a s d, q e       fly forward, left, back, right, down, up\n"
         "  arrows             orbit by 10 degrees                 , . or PageUp PageDown: dolly\n"
         "  [ ]                depth limit - / +                   - =: samples per pixel - / + (squares)\n"
         "  b                  switch backend (OpenCL / Embree)    m or Tab: next display mode, 1-7: a mode\n"
         "  c                  print the camera as a JSON block    S (Shift+s) or Ctrl+s: save the image\n"
         "  r                  back to the scene's camera          h: this help; Esc or closing the window: quit\n";
}

bool ViewControls::set_mode(int mode) {
  if (mode < 0 || mode >= NUM_DISPLAY_MODES) return false;
  uint bit = display_mode_aov(mode);
  if (bit && options_.aovs && !(options_.aovs & bit)) return false;
  mode_ = mode;
  return true;
}

bool ViewControls::key(int k) {
  CameraSpec c = core_.camera();
  float dist = glm::length(c.look_at - c.position);
  float step = 0.05f * dist;
  switch (k) {
    case VKEY_ESCAPE:
      return false;
    case 'w':
      move(fly(c, step, 0, 0));
      break;
    case 's':
      move(fly(c, -step, 0, 0));
      break;
    case 'a':
      move(fly(c, 0, -step, 0));
      break;
    case 'd':
      move(fly(c, 0, step, 0));
      break;
    case 'q':
      move(fly(c, 0, 0, -step));
      break;
    case 'e':
      move(fly(c, 0, 0, step));
      break;
    case VKEY_LEFT:
      move(orbit(c, glm::radians(10.0f), 0));
      break;
    case VKEY_RIGHT:
      move(orbit(c, glm::radians(-10.0f), 0));
      break;
    case VKEY_UP:
      move(orbit(c, 0, glm::radians(10.0f)));
      break;
    case VKEY_DOWN:
      move(orbit(c, 0, glm::radians(-10.0f)));
      break;
    case ',':
    case VKEY_PAGE_UP:
      move(dolly(c, 0.8f));
      break;
    case '.':
    case VKEY_PAGE_DOWN:
      move(dolly(c, 1.25f));
      break;
    case 'z':
      move(zoom(c, 0.8f));
      break;
    case 'x':
      move(zoom(c, 1.25f));
      break;
    case '[':
      core_.set_depth(core_.depth() - 1);
      break;
    case ']':
      core_.set_depth(core_.depth() + 1);
      break;
    case '-':
      core_.set_spp(next_square(core_.spp(), false));
      break;
    case '=':
    case '+':
      core_.set_spp(next_square(core_.spp(), true));
      break;
    case 'b':
      core_.set_backend(core_.backend() == "embree" ? "opencl" : "embree");
      break;
    case 'm':
    case VKEY_TAB:
      for (int i = 1; i <= NUM_DISPLAY_MODES; ++i)
        if (set_mode((mode_ + i) % NUM_DISPLAY_MODES)) break;
      break;
    case 'c':
      message_ = camera_json(c, core_.width(), core_.height(), core_.scene().origin);
      std::fprintf(options_.out, "%s\n", message_.c_str());
      std::fflush(options_.out);
      break;
    case 'S':
    case VKEY_CTRL_S:
      save(core_.frame());
      break;
    case 'r':
      move(home_);
      break;
    case 'p':
      click(core_.width() / 2, core_.height() / 2);
      break;
    case 'h':
    case '?':
      std::fputs(key_help(), options_.out);
      std::fflush(options_.out);
      break;
    default:
      if (k >= '1' && k <= '0' + NUM_DISPLAY_MODES) set_mode(k - '1');
      break;
  }
  return true;
}

void ViewControls::orbit_drag(int dx, int dy) {
  if (dx == 0 && dy == 0) return;
  move(orbit(core_.camera(), -float(dx) * kPi / float(core_.width()), float(dy) * kPi / float(core_.height())));
}

void ViewControls::pan_drag(int dx, int dy) {
  if (dx == 0 && dy == 0) return;
  CameraSpec c = core_.camera();
  float px = pixel_size_at_pivot(c, core_.height());
  move(pan(c, -float(dx) * px, float(dy) * px));
}

void ViewControls::wheel(float clicks, bool zoom_fov) {
  if (clicks == 0.0f) return;
  float factor = std::pow(0.9f, clicks);
  move(zoom_fov ? zoom(core_.camera(), factor) : dolly(core_.camera(), factor));
}

void ViewControls::click(int x, int y) {
  if (x >= 0 && y >= 0 && x < core_.width() && y < core_.height()) core_.pick(x, y);
}

std::vector<unsigned char> ViewControls::display(const ViewFrame& f, const ViewPick& p) const {
  if (!f.image) return std::vector<unsigned char>(3 * size_t(core_.width()) * size_t(core_.height()), 0);
  std::vector<unsigned char> rgb;
  uint bit = display_mode_aov(mode_);
  if (bit && f.gbuffer)
    rgb = aov_rgb8(mode_, aov_channels(*f.gbuffer, bit), f.gbuffer->samples.size());
  else
    rgb = image_rgb8(*f.image);
  if (p.hit && f.gbuffer) {
    const unsigned char yellow[3] = {255, 230, 0};
    outline_object(rgb, *f.gbuffer, p.object, yellow);
  }
  return rgb;
}

std::string ViewControls::status(const ViewFrame& f, const ViewPick& p) const {
  char buf[512];
  std::snprintf(buf, sizeof buf, "%d/%d spp%s | %.1f ms | %.2f Mrays/s | depth %d | %s: %s | %s", f.passes, f.spp,
                f.preview ? " (preview)" : "", f.pass_ms, f.mrays, f.depth, f.backend.c_str(), f.device.c_str(),
                display_mode_name(mode_));
  std::string s = buf;
  if (p.serial) s += p.hit ? " | picked " + p.object_name : " | picked nothing";
  return s;
}

void ViewControls::save(const ViewFrame& f) {
  if (!f.image) return;
  try {
    if (options_.aovs && f.gbuffer)
      write_image_and_aovs(options_.save_path, *f.image, *f.gbuffer, options_.aovs);
    else
      write_image(options_.save_path, *f.image);
    char buf[1024];
    std::snprintf(buf, sizeof buf, "saved %s (%dx%d, %d/%d samples per pixel)", options_.save_path.c_str(),
                  f.image->width, f.image->height, f.passes, f.spp);
    message_ = buf;
    std::fprintf(options_.out, "%s\n", buf);
  } catch (const std::exception& e) {
    message_ = e.what();
    std::fprintf(stderr, "raytree view: %s\n", e.what());
  }
  std::fflush(options_.out);
}

}  // namespace raytree
