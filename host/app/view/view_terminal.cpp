// view_terminal.cpp: raytree view --terminal: the same viewer drawn in the terminal (terminal_image.h), sized to
// it (the image is rendered at the terminal's half-block resolution, less one line for the status), with the
// keys of view_controls.h read from stdin in raw mode. It draws on the alternate screen and restores the terminal
// however it ends; what the viewer prints (picks, the camera, saves) is shown in the status line and printed on
// stdout after the terminal is restored.
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <string>

#include "app/view/terminal_image.h"
#include "app/view/view.h"
#include "app/view/view_controls.h"
#include "util/errors.h"

namespace raytree {
namespace {

volatile std::sig_atomic_t g_stop = 0;

extern "C" void on_stop_signal(int) { g_stop = 1; }

// Raw mode, the alternate screen and a hidden cursor for as long as it lives.
class RawTerminal {
 public:
  RawTerminal() {
    if (tcgetattr(STDIN_FILENO, &saved_) != 0)
      throw RuntimeError("raytree view --terminal: cannot read the terminal's mode");
    termios raw = saved_;
    raw.c_lflag &= ~tcflag_t(ICANON | ECHO);
    raw.c_iflag &= ~tcflag_t(IXON | ICRNL);  // Ctrl+S reaches us; Enter is Enter
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    tcsetattr(STDIN_FILENO, TCSANOW, &raw);
    std::fputs("\x1b[?1049h\x1b[?25l\x1b[2J", stdout);
    std::fflush(stdout);
  }
  ~RawTerminal() {
    std::fputs("\x1b[0m\x1b[?25h\x1b[?1049l", stdout);
    std::fflush(stdout);
    tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }

 private:
  termios saved_{};
};

// The keys in `in` (consumed), as view_controls.h numbers them; a lone Esc is Escape.
std::vector<int> parse_keys(std::string& in) {
  std::vector<int> keys;
  size_t i = 0;
  while (i < in.size()) {
    unsigned char c = (unsigned char)in[i];
    if (c == 0x1b) {
      if (i + 1 == in.size()) {
        keys.push_back(VKEY_ESCAPE), ++i;
        continue;
      }
      if (in[i + 1] == '[' && i + 2 < in.size()) {
        char k = in[i + 2];
        int code = k == 'A' ? VKEY_UP : k == 'B' ? VKEY_DOWN : k == 'C' ? VKEY_RIGHT : k == 'D' ? VKEY_LEFT : 0;
        if (code) {
          keys.push_back(code), i += 3;
          continue;
        }
        if ((k == '5' || k == '6') && i + 3 < in.size() && in[i + 3] == '~') {
          keys.push_back(k == '5' ? VKEY_PAGE_UP : VKEY_PAGE_DOWN), i += 4;
          continue;
        }
      }
      keys.push_back(VKEY_ESCAPE), ++i;  // an unknown sequence: Esc, then its bytes as keys
      continue;
    }
    if (c == 0x13)
      keys.push_back(VKEY_CTRL_S);
    else if (c == '\t')
      keys.push_back(VKEY_TAB);
    else if (c == 0x03)
      keys.push_back(VKEY_ESCAPE);  // Ctrl+C
    else if (c >= 32 && c < 127)
      keys.push_back(c);
    ++i;
  }
  in.clear();
  return keys;
}

}  // namespace

int run_view_terminal(Scene scene, ViewOptions options, ViewUiOptions ui, const ViewArgs& args) {
  if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO))
    throw InputError("raytree view --terminal needs a terminal on stdin and stdout");
  TermColors colors = parse_term_colors(args.colors);
  TermSize ts = terminal_size(STDOUT_FILENO);
  auto [w0, h0] = render_size(scene, options.render);
  auto [w, h] = fit_to_terminal(w0, h0, ts.cols, std::max(1, ts.rows - 1));
  options.render.width = w, options.render.height = h;
  FILE* log = std::tmpfile();  // what the viewer prints, shown after the terminal is restored
  if (!log) throw RuntimeError("raytree view --terminal: cannot make a temporary file");
  options.out = log;
  ui.out = log;
  int wake[2];
  if (pipe(wake) != 0) throw RuntimeError("raytree view --terminal: cannot make a pipe");
  options.on_update = [fd = wake[1]] {
    char c = 1;
    (void)!write(fd, &c, 1);
  };
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  std::signal(SIGHUP, on_stop_signal);
  int code = 0;
  {
    RawTerminal raw;
    ViewerCore core(std::move(scene), std::move(options));
    ViewControls controls(core, ui);
    unsigned long long shown_serial = 0, shown_pick = 0;
    int shown_mode = -1;
    std::string shown_message;
    std::string input;
    bool running = true;
    while (running && !g_stop) {
      pollfd fds[2] = {{STDIN_FILENO, POLLIN, 0}, {wake[0], POLLIN, 0}};
      poll(fds, 2, 100);
      if (fds[1].revents & POLLIN) {
        char buf[64];
        (void)!read(wake[0], buf, sizeof buf);
      }
      if (fds[0].revents & POLLIN) {
        char buf[256];
        ssize_t n = read(STDIN_FILENO, buf, sizeof buf);
        if (n > 0) input.append(buf, size_t(n));
        for (int k : parse_keys(input))
          if (!controls.key(k)) running = false;
      }
      if (core.fatal()) {
        code = core.exit_code();
        break;
      }
      ViewFrame f = core.frame();
      ViewPick p = core.last_pick();
      if (f.serial == shown_serial && p.serial == shown_pick && controls.mode() == shown_mode &&
          controls.message() == shown_message)
        continue;
      shown_serial = f.serial, shown_pick = p.serial, shown_mode = controls.mode(), shown_message = controls.message();
      std::vector<unsigned char> rgb = controls.display(f, p);
      std::string status = controls.status(f, p);
      if (p.serial) status = p.line + " | " + status;
      if (!shown_message.empty()) status = shown_message + " | " + status;
      if (int(status.size()) > ts.cols) status.resize(size_t(ts.cols));
      std::string out = "\x1b[H" + terminal_image(rgb.data(), w, h, colors) + "\x1b[0m\x1b[K" + status;
      std::fwrite(out.data(), 1, out.size(), stdout);
      std::fflush(stdout);
    }
    if (core.fatal()) std::fprintf(log, "raytree: %s\n", core.error().c_str());
  }
  close(wake[0]);
  close(wake[1]);
  std::rewind(log);
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, log)) > 0) std::fwrite(buf, 1, n, code ? stderr : stdout);
  std::fclose(log);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGHUP, SIG_DFL);
  return code;
}

}  // namespace raytree
