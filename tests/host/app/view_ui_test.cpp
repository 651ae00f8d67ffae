// view_ui_test.cpp: raytree view and the terminal preview as a person uses them. The window runs under Xvfb;
// xdotool clicks, drags and types, ImageMagick's `import` takes screenshots of the window, and the checks hold
// them against `raytree render` and `raytree pick` of the same camera: the converged image within the parity
// tolerance (at most 0.1% of the pixels more than 2/255 apart), the pick lines exactly, each AOV mode exactly what
// its AOV file holds, the picked object's outline, the drag's new camera (printed by `c`) rendered again, the
// image saved by S. The terminal preview and `view --terminal` run under tmux, and `capture-pane -e` must hold the
// colour cells of the image. Each needs its tools: without one, the test says "skipped: TOOL missing".
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <thread>

#include "app/view/display.h"
#include "app/view/terminal_image.h"
#include "app/view/view.h"
#include "test_util.h"

#include <nlohmann/json.hpp>

namespace raytree {
namespace {

using Clock = std::chrono::steady_clock;

test::CliResult sh(const std::string& cmd) { return test::run_shell(cmd); }

bool have(const std::string& tool) { return sh("command -v " + tool + " >/dev/null").code == 0; }

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// Polls `done` every 50 ms for up to `seconds`.
template <class F>
bool wait_until(F done, double seconds) {
  auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (Clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return true;
}

std::string scene_path(const std::string& f) { return std::string(RAYTREE_SCENES) + "/" + f; }

// An 8-bit RGB image as a PNG holds it (screenshots and raytree's own PNGs alike).
struct Rgb8 {
  int w = 0, h = 0;
  std::vector<unsigned char> px;
};

Rgb8 read_rgb8(const std::string& path) {
  Rgb8 img;
  Channels c = read_channels(path, &img.w, &img.h);
  size_t stride = c.names.size();
  EXPECT_GE(stride, 3u) << path;
  for (size_t i = 0; i < size_t(img.w) * size_t(img.h); ++i)
    for (size_t k = 0; k < 3; ++k) img.px.push_back((unsigned char)std::lround(255.0f * c.data[i * stride + k]));
  return img;
}

// The share of pixels with a channel more than `tol` steps apart.
double share_differing(const Rgb8& a, const Rgb8& b, int tol) {
  EXPECT_EQ(a.w, b.w);
  EXPECT_EQ(a.h, b.h);
  if (a.px.size() != b.px.size()) return 1.0;
  size_t bad = 0, n = a.px.size() / 3;
  for (size_t i = 0; i < n; ++i) {
    bool differs = false;
    for (size_t k = 0; k < 3; ++k) differs = differs || std::abs(int(a.px[3 * i + k]) - int(b.px[3 * i + k])) > tol;
    bad += differs;
  }
  return double(bad) / double(n);
}

constexpr double kParity = 0.001;  // at most 0.1% of the pixels more than 2/255 apart

// The pixel where a world point appears in a w x h image of the scene's camera.
std::pair<int, int> project(const CameraSpec& spec, glm::vec3 p, int w, int h) {
  Camera c = make_camera(spec, w, h);
  glm::mat3 m(glm::vec3(c.corner.x, c.corner.y, c.corner.z), glm::vec3(c.du.x, c.du.y, c.du.z),
              glm::vec3(c.dv.x, c.dv.y, c.dv.z));
  glm::vec3 k = glm::inverse(m) * (p - glm::vec3(c.origin.x, c.origin.y, c.origin.z));  // (s, s x, s y)
  return {int(k.y / k.x), int(k.z / k.x)};
}

// An Xvfb display of its own (-displayfd picks a free one), and raytree view on it.
class XSession {
 public:
  explicit XSession(const test::TempDir& dir) : dir_(dir) {
    sh("Xvfb -displayfd 3 -screen 0 320x240x24 -nolisten tcp 3>" + dir_.path("display") + " >" + dir_.path("xvfb.log") +
       " 2>&1 & echo $! >" + dir_.path("xvfb.pid"));
    xvfb_pid_ = std::atoi(slurp(dir_.path("xvfb.pid")).c_str());
    ok_ = wait_until([&] { return slurp(dir_.path("display")).find('\n') != std::string::npos; }, 20);
    display_ = ":" + lines_of(slurp(dir_.path("display"))).at(0);
  }
  ~XSession() {
    if (viewer_pid_ > 1 && !finished()) kill(viewer_pid_, SIGKILL);
    if (xvfb_pid_ > 1) kill(xvfb_pid_, SIGTERM);
  }
  bool ok() const { return ok_; }
  std::string x(const std::string& cmd) const { return "DISPLAY=" + display_ + " " + cmd; }

  // Starts raytree view; its stdout, stderr and exit code go to files.
  void start_viewer(const std::string& args) {
    std::string script = "cd " + dir_.path("") + " || exit 1; DISPLAY=" + display_ + " " + RAYTREE_EXE + " view " +
                         args + " >view.out 2>view.err & echo $! >view.pid; wait $!; echo $? >view.rc";
    std::remove(dir_.path("view.rc").c_str());
    sh("sh -c '" + script + "' >/dev/null 2>&1 &");
    wait_until([&] { return !slurp(dir_.path("view.pid")).empty(); }, 10);
    viewer_pid_ = std::atoi(slurp(dir_.path("view.pid")).c_str());
  }
  std::string out() const { return slurp(dir_.path("view.out")); }
  std::string err() const { return slurp(dir_.path("view.err")); }
  bool finished() const { return !slurp(dir_.path("view.rc")).empty(); }
  int rc() const { return std::atoi(slurp(dir_.path("view.rc")).c_str()); }
  int viewer_pid() const { return viewer_pid_; }

  bool find_window() {
    return wait_until(
        [&] {
          window_ = lines_of(sh(x("xdotool search --name '^raytree view: '")).out).empty()
                        ? ""
                        : lines_of(sh(x("xdotool search --name '^raytree view: '")).out).at(0);
          return !window_.empty() && window_.find_first_not_of("0123456789") == std::string::npos;
        },
        30);
  }
  std::string title() const { return sh(x("xdotool getwindowname " + window_)).out; }
  bool title_has(const std::string& part, double seconds = 30) const {
    return wait_until([&] { return title().find(part) != std::string::npos; }, seconds);
  }
  void xdo(const std::string& args) const { sh(x("xdotool " + args)); }
  void click(int px, int py) const {
    xdo("mousemove --window " + window_ + " " + std::to_string(px) + " " + std::to_string(py) + " click 1");
  }
  void key(const std::string& k) const { xdo("key " + k); }
  Rgb8 shot(const std::string& name) const {
    sh(x("import -window " + window_ + " PNG24:" + dir_.path(name)));  // RGB even where every pixel is grey
    return read_rgb8(dir_.path(name));
  }
  // The number of frames shown so far that completed their samples (--timings lines).
  int converged(int spp) const {
    int n = 0;
    for (const std::string& l : lines_of(err()))
      n += l.find("view-timing: frame") != std::string::npos &&
           l.find(" " + std::to_string(spp) + "/" + std::to_string(spp) + " spp") != std::string::npos;
    return n;
  }
  std::vector<std::string> out_lines_starting(const std::string& prefix) const {
    std::vector<std::string> v;
    for (const std::string& l : lines_of(out()))
      if (l.rfind(prefix, 0) == 0) v.push_back(l);
    return v;
  }
  const std::string& window() const { return window_; }

 private:
  const test::TempDir& dir_;
  int xvfb_pid_ = 0, viewer_pid_ = 0;
  bool ok_ = false;
  std::string display_, window_;
};

std::string render_ref(const std::string& scene, const std::string& out, const std::string& extra) {
  test::CliResult r = test::run_raytree(
      "render " + scene + " --width 160 --height 120 --spp 4 --aa jittered --quiet -o " + out + " " + extra);
  EXPECT_EQ(r.code, 0) << r.out;
  return out;
}

// whitted.json with its camera replaced by a printed "camera" block.
std::string scene_with_camera(const test::TempDir& dir, const std::string& name, const std::string& block) {
  std::ifstream in(scene_path("whitted.json"));
  nlohmann::json j = nlohmann::json::parse(in);
  j["camera"] = nlohmann::json::parse("{" + block + "}")["camera"];
  return dir.write(name, j.dump());
}

bool skip_window_test(std::string& why) {
  if (!view_has_window()) return why = "skipped: SDL2 missing", true;
  for (const char* tool : {"Xvfb", "xdotool", "import"})
    if (!have(tool)) return why = std::string("skipped: ") + tool + " missing", true;
  return false;
}

// Without a window to open, raytree view says why and exits 1; bad options exit 2 before anything opens.
TEST(ViewCli, NoWindowAndBadOptions) {
  test::CliResult r = test::run_raytree("view " + scene_path("whitted.json"), "env -u DISPLAY -u WAYLAND_DISPLAY");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(view_has_window() ? "cannot open a window" : "built without a window"), std::string::npos)
      << r.out;
  r = test::run_raytree("view " + scene_path("whitted.json") + " --aa adaptive");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("adaptive"), std::string::npos) << r.out;
  r = test::run_raytree("view " + scene_path("whitted.json") + " --terminal", "</dev/null");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("needs a terminal"), std::string::npos) << r.out;
  r = test::run_raytree("render " + scene_path("whitted.json") + " -o - --aov depth");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--aov needs -o FILE"), std::string::npos) << r.out;
  r = test::run_raytree("render " + scene_path("whitted.json") + " -o x.png --preview --colors 16");
  EXPECT_EQ(r.code, 2) << r.out;
}

TEST(ViewWindow, AsAPersonUsesIt) {
  std::string why;
  if (skip_window_test(why)) GTEST_SKIP() << why;
  test::TempDir dir("view-window");
  XSession xs(dir);
  ASSERT_TRUE(xs.ok()) << slurp(dir.path("xvfb.log"));
  const std::string aovs = "depth,position,normal,albedo,object,material";
  xs.start_viewer(scene_path("whitted.json") + " --width 160 --height 120 --spp 4 --aa jittered --timings --aov " +
                  aovs + " -o " + dir.path("saved.png"));
  ASSERT_TRUE(xs.find_window()) << xs.err();
  xs.xdo("windowfocus " + xs.window());

  // Converged, the window is `raytree render` of the same camera.
  ASSERT_TRUE(wait_until([&] { return xs.converged(4) >= 1; }, 60)) << xs.err();
  Rgb8 start = xs.shot("start.png");
  Rgb8 ref = read_rgb8(render_ref(scene_path("whitted.json"), dir.path("ref.png"), ""));
  EXPECT_LE(share_differing(start, ref, 2), kParity);

  // A click on the glass sphere prints what raytree pick prints there, and outlines the sphere.
  Scene scene = test::load_render_ready(scene_path("whitted.json"));
  auto [gx, gy] = project(scene.camera, glm::vec3(-0.5f, 1.3f, 1.6f), 160, 120);
  std::string pick = "pick " + scene_path("whitted.json") + " --width 160 --height 120 ";
  std::string glass = test::run_raytree(pick + std::to_string(gx) + " " + std::to_string(gy)).out;
  ASSERT_NE(glass.find("\"glass sphere\""), std::string::npos) << glass;
  xs.click(gx, gy);
  std::string prefix = std::to_string(gx) + " " + std::to_string(gy) + ":";
  ASSERT_TRUE(wait_until([&] { return !xs.out_lines_starting(prefix).empty(); }, 30)) << xs.out() << xs.err();
  EXPECT_EQ(xs.out_lines_starting(prefix).at(0) + "\n", glass);
  ASSERT_TRUE(xs.title_has("picked glass sphere")) << xs.title();
  Rgb8 outlined = xs.shot("outlined.png");
  int ring = 0, other = 0;
  for (size_t i = 0; i < outlined.px.size() / 3; ++i)
    if (!std::equal(&outlined.px[3 * i], &outlined.px[3 * i] + 3, &start.px[3 * i])) {
      bool yellow = outlined.px[3 * i] == 255 && outlined.px[3 * i + 1] == 230 && outlined.px[3 * i + 2] == 0;
      (yellow ? ring : other)++;
    }
  EXPECT_GT(ring, 50);  // the sphere's rim is about 2 pi 30 pixels long
  EXPECT_EQ(other, 0);

  // A click on the sky: a miss, as raytree pick says, and the outline goes.
  std::string sky = test::run_raytree(pick + "80 1").out;
  ASSERT_EQ(sky, "80 1: miss\n");
  xs.click(80, 1);
  ASSERT_TRUE(wait_until([&] { return !xs.out_lines_starting("80 1:").empty(); }, 30)) << xs.out();
  EXPECT_EQ(xs.out_lines_starting("80 1:").at(0) + "\n", sky);
  ASSERT_TRUE(xs.title_has("picked nothing")) << xs.title();
  EXPECT_EQ(share_differing(xs.shot("unpicked.png"), start, 0), 0.0);

  // A drag orbits: another camera (printed by c), another image, and that image is the new camera's render.
  xs.key("c");
  ASSERT_TRUE(wait_until([&] { return xs.out_lines_starting("\"camera\"").size() == 1; }, 10)) << xs.out();
  xs.xdo("mousemove --window " + xs.window() + " 80 60 mousedown 1 mousemove --window " + xs.window() +
         " 110 70 mouseup 1");
  xs.key("c");
  ASSERT_TRUE(wait_until([&] { return xs.out_lines_starting("\"camera\"").size() == 2; }, 10)) << xs.out();
  std::vector<std::string> cams = xs.out_lines_starting("\"camera\"");
  EXPECT_NE(cams[0], cams[1]);
  ASSERT_TRUE(wait_until([&] { return xs.converged(4) >= 2; }, 60)) << xs.err();
  Rgb8 moved = xs.shot("moved.png");
  EXPECT_GT(share_differing(moved, start, 2), 0.2);
  std::string moved_scene = scene_with_camera(dir, "moved.json", cams[1]);
  EXPECT_LE(share_differing(moved, read_rgb8(render_ref(moved_scene, dir.path("moved_ref.png"), "")), 2), kParity);

  // Keys: the depth limit and the samples per pixel, then flying forward.
  xs.key("bracketleft");
  EXPECT_TRUE(xs.title_has("depth 4")) << xs.title();
  xs.key("bracketright");
  EXPECT_TRUE(xs.title_has("depth 5")) << xs.title();
  xs.key("equal");
  EXPECT_TRUE(xs.title_has("/9 spp")) << xs.title();
  xs.key("minus");
  EXPECT_TRUE(xs.title_has("4/4 spp")) << xs.title();
  xs.key("w");
  xs.key("c");
  ASSERT_TRUE(wait_until([&] { return xs.out_lines_starting("\"camera\"").size() == 3; }, 10)) << xs.out();
  std::string flown = xs.out_lines_starting("\"camera\"").at(2);
  EXPECT_NE(flown, cams[1]);
  std::string flown_scene = scene_with_camera(dir, "flown.json", flown);

  // The Embree path, by its key: the Embree render of the same camera.
  xs.key("b");
  ASSERT_TRUE(xs.title_has("| embree: ")) << xs.title();
  ASSERT_TRUE(wait_until(
      [&] {
        return xs.title().find("4/4 spp") != std::string::npos && xs.title().find("| embree: ") != std::string::npos;
      },
      60))
      << xs.title();
  Rgb8 embree = xs.shot("embree.png");
  std::string embree_ref = render_ref(flown_scene, dir.path("embree_ref.png"), "--backend embree --aov " + aovs);
  Rgb8 eref = read_rgb8(embree_ref);
  EXPECT_LE(share_differing(embree, eref, 2), kParity);

  // Each AOV mode shows what the AOV file holds.
  const char* modes[] = {"depth", "position", "normal", "albedo", "object", "material"};
  for (int m = DISPLAY_DEPTH; m <= DISPLAY_MATERIAL; ++m) {
    SCOPED_TRACE(modes[m - 1]);
    xs.key(std::to_string(m + 1));
    ASSERT_TRUE(xs.title_has(std::string(" | ") + modes[m - 1] + " | picked")) << xs.title();
    Rgb8 shown = xs.shot(std::string("mode-") + modes[m - 1] + ".png");
    int w = 0, h = 0;
    Channels file = read_channels(dir.path(std::string("embree_ref.") + modes[m - 1] + ".exr"), &w, &h);
    Rgb8 expected{w, h, aov_rgb8(m, file, size_t(w) * size_t(h))};
    EXPECT_EQ(share_differing(shown, expected, 0), 0.0);
  }
  xs.key("1");
  ASSERT_TRUE(xs.title_has(" | image | picked")) << xs.title();

  // S (Shift+s) saves the image, with the AOVs beside it, as render writes them.
  xs.key("shift+s");
  ASSERT_TRUE(wait_until([&] { return !xs.out_lines_starting("saved ").empty(); }, 10)) << xs.out() << xs.err();
  EXPECT_LE(share_differing(read_rgb8(dir.path("saved.png")), eref, 2), kParity);
  EXPECT_TRUE(std::filesystem::exists(dir.path("saved.depth.exr")));

  // Esc quits, cleanly.
  xs.key("Escape");
  ASSERT_TRUE(wait_until([&] { return xs.finished(); }, 20)) << xs.title() << "\n" << xs.out() << xs.err();
  EXPECT_EQ(xs.rc(), 0) << xs.err();
  EXPECT_EQ(xs.err().find("raytree:"), std::string::npos) << xs.err();
}

// Closing the window (SDL's quit event, which SIGTERM raises too) ends the viewer cleanly mid-refinement.
TEST(ViewWindow, ClosingQuitsCleanly) {
  std::string why;
  if (skip_window_test(why)) GTEST_SKIP() << why;
  test::TempDir dir("view-close");
  XSession xs(dir);
  ASSERT_TRUE(xs.ok());
  xs.start_viewer(scene_path("whitted.json") + " --width 96 --height 72 --spp 256 --timings");
  ASSERT_TRUE(xs.find_window()) << xs.err();
  ASSERT_TRUE(wait_until([&] { return xs.err().find("view-timing: frame 2,") != std::string::npos; }, 60)) << xs.err();
  ASSERT_GT(xs.viewer_pid(), 1);
  kill(xs.viewer_pid(), SIGTERM);
  ASSERT_TRUE(wait_until([&] { return xs.finished(); }, 20));
  EXPECT_EQ(xs.rc(), 0) << xs.err();
  EXPECT_EQ(xs.err().find("raytree:"), std::string::npos) << xs.err();
}

// A tmux server of its own, one pane of cols x rows.
class Tmux {
 public:
  Tmux(int cols, int rows, const std::string& command)
      : socket_("raytree-test-" + std::to_string(::getpid()) + "-" + std::to_string(++count_)) {
    test::CliResult r = sh(tmux() + " new-session -d -x " + std::to_string(cols) + " -y " + std::to_string(rows) +
                           " -s t \"" + command + "; printf RC=\\$?; sleep 60\"");  // no newline: nothing scrolls
    EXPECT_EQ(r.code, 0) << r.out;
  }
  ~Tmux() { sh(tmux() + " kill-server"); }
  std::string capture(bool escapes = true) const {
    return sh(tmux() + " capture-pane -p " + (escapes ? "-e " : "") + "-t t").out;
  }
  void keys(const std::string& k) const { sh(tmux() + " send-keys -t t " + k); }

 private:
  std::string tmux() const { return "tmux -L " + socket_ + " -f /dev/null"; }
  std::string socket_;
  static inline int count_ = 0;
};

// A terminal cell as tmux holds it: its character and colours (-1: the default; >= 0x1000000: an RGB colour
// 0x1RRGGBB; else a palette index).
struct Cell {
  std::string ch;
  int fg = -1, bg = -1;
};

// The cells of capture-pane -e's text, line by line (SGR colour codes applied, their state carried from line to
// line as tmux writes them; other escapes ignored).
std::vector<std::vector<Cell>> parse_cells(const std::string& text) {
  std::vector<std::vector<Cell>> rows;
  int fg = -1, bg = -1;
  for (const std::string& line : lines_of(text)) {
    std::vector<Cell> row;
    for (size_t i = 0; i < line.size();) {
      if (line[i] == '\x1b' && i + 1 < line.size() && line[i + 1] == '[') {
        size_t end = line.find_first_of("ABCDEFGHJKSTfmnsulh", i + 2);
        if (end == std::string::npos) break;
        if (line[end] == 'm') {
          std::vector<int> p;
          std::stringstream ss(line.substr(i + 2, end - i - 2));
          for (std::string t; std::getline(ss, t, ';');) p.push_back(t.empty() ? 0 : std::stoi(t));
          if (p.empty()) p.push_back(0);
          for (size_t k = 0; k < p.size(); ++k) {
            int& target = (p[k] == 38 || (p[k] >= 30 && p[k] <= 39)) ? fg : bg;
            if (p[k] == 0)
              fg = bg = -1;
            else if ((p[k] == 38 || p[k] == 48) && k + 1 < p.size() && p[k + 1] == 2 && k + 4 < p.size())
              target = 0x1000000 | (p[k + 2] << 16) | (p[k + 3] << 8) | p[k + 4], k += 4;
            else if ((p[k] == 38 || p[k] == 48) && k + 2 < p.size() && p[k + 1] == 5)
              target = p[k + 2], k += 2;
            else if (p[k] == 39)
              fg = -1;
            else if (p[k] == 49)
              bg = -1;
          }
        }
        i = end + 1;
        continue;
      }
      size_t len = (unsigned char)line[i] >= 0xf0   ? 4
                   : (unsigned char)line[i] >= 0xe0 ? 3
                   : (unsigned char)line[i] >= 0xc0 ? 2
                                                    : 1;
      row.push_back({line.substr(i, len), fg, bg});
      i += len;
    }
    rows.push_back(row);
  }
  return rows;
}

// How many of the image's half-block cells (rows of `cells` from the top) differ from the PNG's pixels by more than
// tol in a channel.
int cells_off(const std::vector<std::vector<Cell>>& cells, const Rgb8& img, int tol) {
  int off = 0;
  for (int r = 0; r < (img.h + 1) / 2; ++r)
    for (int c = 0; c < img.w; ++c) {
      if (size_t(r) >= cells.size() || size_t(c) >= cells[size_t(r)].size()) {
        ++off;
        continue;
      }
      const Cell& cell = cells[size_t(r)][size_t(c)];
      const unsigned char* top = &img.px[3 * (size_t(2 * r) * size_t(img.w) + size_t(c))];
      bool ok = cell.ch == "\xe2\x96\x80" && cell.fg >= 0x1000000;
      for (int k = 0; ok && k < 3; ++k) ok = std::abs(((cell.fg >> (16 - 8 * k)) & 0xff) - top[k]) <= tol;
      if (ok && 2 * r + 1 < img.h) {
        const unsigned char* bottom = top + 3 * size_t(img.w);
        ok = cell.bg >= 0x1000000;
        for (int k = 0; ok && k < 3; ++k) ok = std::abs(((cell.bg >> (16 - 8 * k)) & 0xff) - bottom[k]) <= tol;
      }
      off += !ok;
    }
  return off;
}

TEST(TerminalPreview, HalfBlocksUnderTmux) {
  if (!have("tmux")) GTEST_SKIP() << "skipped: tmux missing";
  test::TempDir dir("preview");
  // 40 x 21 cells hold 40 x 40 pixels (a line is left for the prompt): the 40 x 40 image is drawn unscaled.
  std::string render = std::string(RAYTREE_EXE) + " render " + scene_path("whitted.json") +
                       " --width 40 --height 40 --quiet --preview -o ";
  {
    Tmux t(40, 21, render + dir.path("true.png") + " --colors 24bit");
    ASSERT_TRUE(wait_until([&] { return t.capture(false).find("RC=0") != std::string::npos; }, 60)) << t.capture(false);
    Rgb8 img = read_rgb8(dir.path("true.png"));  // the file is written too
    ASSERT_EQ(img.w, 40);
    EXPECT_EQ(cells_off(parse_cells(t.capture()), img, 0), 0) << t.capture();
  }
  {
    Tmux t(40, 21, render + dir.path("256.png") + " --colors 256");
    ASSERT_TRUE(wait_until([&] { return t.capture(false).find("RC=0") != std::string::npos; }, 60));
    Rgb8 img = read_rgb8(dir.path("256.png"));
    std::vector<std::vector<Cell>> cells = parse_cells(t.capture());
    int off = 0;
    for (int r = 0; r < 20; ++r)
      for (int c = 0; c < 40; ++c) {
        const unsigned char* top = &img.px[3 * (size_t(2 * r) * 40 + size_t(c))];
        const Cell& cell = cells.at(size_t(r)).at(size_t(c));
        off += cell.fg != xterm256_index(top) || cell.bg != xterm256_index(top + 3 * 40);
      }
    EXPECT_EQ(off, 0) << t.capture();
  }
  {
    Tmux t(40, 21, render + dir.path("ascii.png") + " --colors ascii");
    ASSERT_TRUE(wait_until([&] { return t.capture(false).find("RC=0") != std::string::npos; }, 60));
    Rgb8 img = read_rgb8(dir.path("ascii.png"));
    std::vector<std::string> want = lines_of(terminal_image(img.px.data(), 40, 40, TermColors::ascii));
    std::vector<std::string> got = lines_of(t.capture(false));
    ASSERT_GE(got.size(), 20u);
    for (size_t r = 0; r < 20; ++r) {
      std::string g = got[r];
      g.resize(40, ' ');  // tmux drops trailing blanks
      EXPECT_EQ(g, want[r]) << "row " << r;
    }
  }
  {
    // A larger image is scaled down to fit, keeping its aspect ratio: 160 x 120 into 40 x 40 pixels is 40 x 30.
    Tmux t(40, 21,
           std::string(RAYTREE_EXE) + " render " + scene_path("whitted.json") +
               " --width 160 --height 120 --quiet --colors 24bit -o -");
    ASSERT_TRUE(wait_until([&] { return t.capture(false).find("RC=0") != std::string::npos; }, 60));
    std::vector<std::vector<Cell>> cells = parse_cells(t.capture());
    ASSERT_GE(cells.size(), 16u);
    EXPECT_EQ(cells[14].size(), 40u);
    EXPECT_EQ(cells[14][0].ch, "\xe2\x96\x80");
    EXPECT_NE(cells[15].empty() ? "" : cells[15][0].ch, "\xe2\x96\x80");
  }
}

TEST(TerminalPreview, ViewInTheTerminal) {
  if (!have("tmux")) GTEST_SKIP() << "skipped: tmux missing";
  test::TempDir dir("view-terminal");
  // 640 x 480 fits 40 x 20 cells (40 x 40 pixels) as 40 x 30: the viewer renders at that size.
  Tmux t(40, 21,
         std::string(RAYTREE_EXE) + " view " + scene_path("whitted.json") + " --terminal --spp 1 --colors 24bit");
  ASSERT_TRUE(wait_until([&] { return t.capture(false).find("1/1 spp") != std::string::npos; }, 60))
      << t.capture(false);
  test::CliResult r = test::run_raytree("render " + scene_path("whitted.json") +
                                        " --width 40 --height 30 --spp 1 --quiet -o " + dir.path("ref.png"));
  ASSERT_EQ(r.code, 0) << r.out;
  Rgb8 ref = read_rgb8(dir.path("ref.png"));
  std::string first = t.capture();
  EXPECT_EQ(cells_off(parse_cells(first), ref, 2), 0) << first;
  // c prints the camera (in the status line); d flies right: another image.
  t.keys("c");
  ASSERT_TRUE(wait_until([&] { return t.capture(false).find("\"camera\"") != std::string::npos; }, 10))
      << t.capture(false);
  t.keys("d");
  ASSERT_TRUE(wait_until([&] { return cells_off(parse_cells(t.capture()), ref, 2) > 50; }, 30)) << t.capture();
  // Esc restores the terminal and prints what was shown (the camera block).
  t.keys("Escape");
  ASSERT_TRUE(wait_until([&] { return t.capture(false).find("RC=0") != std::string::npos; }, 20)) << t.capture(false);
  EXPECT_NE(t.capture(false).find("\"camera\": {"), std::string::npos) << t.capture(false);
}

}  // namespace
}  // namespace raytree
