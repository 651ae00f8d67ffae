// terminal_image.h: an image drawn in a terminal (raytree render --preview, raytree view --terminal): two pixels
// per character cell, the upper half block U+2580 with the upper pixel as its foreground and the lower as its
// background, in 24-bit colour, else the 256-colour palette, else an ASCII ramp of the cell's brightness. Images
// are scaled down (never up) to fit the terminal, keeping their aspect ratio (a cell is about twice as tall as
// wide, so a half-block pixel is about square).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace raytree {

enum class TermColors { truecolor, xterm256, ascii };

// From the environment: $COLORTERM "truecolor" or "24bit": truecolor; else $TERM naming 256 colours: xterm256;
// else ascii (a dumb or unknown terminal).
TermColors detect_term_colors();

// "auto" (detect_term_colors), "24bit" (or "truecolor"), "256" or "ascii"; InputError otherwise.
TermColors parse_term_colors(const std::string& name);

struct TermSize {
  int cols = 80, rows = 24;
};

// The terminal's size on fd (TIOCGWINSZ), else $COLUMNS and $LINES, else 80 x 24.
TermSize terminal_size(int fd);

// The largest size within w x h (the same or smaller) with the image's aspect ratio, at most `cols` pixels wide
// and 2 * rows tall.
std::pair<int, int> fit_to_terminal(int w, int h, int cols, int rows);

// An 8-bit RGB image resized to w2 x h2 (each pixel the mean of the source pixels it covers).
std::vector<unsigned char> resize_rgb8(const std::vector<unsigned char>& rgb, int w, int h, int w2, int h2);

// The text that draws a w x h 8-bit RGB image (rows of (h + 1) / 2 cells, each ending in "\x1b[0m\n"); colour
// codes are written only where they change along a row.
std::string terminal_image(const unsigned char* rgb, int w, int h, TermColors mode);

// The 256-colour palette index nearest to an RGB colour (the 6x6x6 cube or the grey ramp).
int xterm256_index(const unsigned char* rgb);

}  // namespace raytree
