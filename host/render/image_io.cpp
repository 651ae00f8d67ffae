// image_io.cpp: see image_io.h.
#include "render/image_io.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "util/atomic_file.h"
#include "util/errors.h"

namespace fs = std::filesystem;

namespace raytree {

static std::string lower_ext(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = char(std::tolower((unsigned char)c));
  return e;
}

void check_output_path(const std::string& path) {
  std::string e = lower_ext(path);
  if (e != ".png" && e != ".exr" && e != ".hdr")
    throw InputError(path + ": unsupported output format '" + e + "' (expected .png, .exr or .hdr)");
  if (is_special_file(path))  // write_atomically's rename would replace the device or pipe with the image
    throw InputError(path + ": not a regular file (images are written whole, through a temporary file beside it)");
}

// Writes `data` (in `type`, spec's channels interleaved) to a temporary file beside path, then renames it into
// place; on failure nothing is left behind. Its callers check path first (check_output_path).
static void write_atomically(const std::string& path, const OIIO::ImageSpec& spec, OIIO::TypeDesc type,
                             const void* data) {
  fs::path target(path);
  fs::path tmp =
      target.parent_path() / ("." + target.stem().string() + unique_temp_suffix() + target.extension().string());
  auto out = OIIO::ImageOutput::create(tmp.string());
  if (!out) throw RuntimeError(path + ": cannot write image: " + OIIO::geterror());
  bool ok = out->open(tmp.string(), spec) && out->write_image(type, data) && out->close();
  std::error_code ec;
  if (!ok) {
    std::string err = out->geterror();
    fs::remove(tmp, ec);
    throw RuntimeError(path + ": cannot write image: " + (err.empty() ? "unknown error" : err));
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw RuntimeError(path + ": cannot write image: " + ec.message());
  }
}

// An EXR's data window inside its display window, and its string attributes.
static void set_frame(OIIO::ImageSpec& spec, const Image& frame, const ImageAttributes& attributes) {
  if (frame.is_region()) {
    spec.x = frame.x0, spec.y = frame.y0;
    spec.full_x = 0, spec.full_y = 0, spec.full_width = frame.full_width, spec.full_height = frame.full_height;
  }
  for (const auto& [name, value] : attributes) spec.attribute(name, value);
}

void write_image(const std::string& path, const Image& img, const ImageAttributes& attributes) {
  check_output_path(path);
  std::string ext = lower_ext(path);
  bool png = ext == ".png";
  OIIO::ImageSpec spec(img.width, img.height, 3, png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  if (ext == ".exr") set_frame(spec, img, attributes);
  if (!png) return write_atomically(path, spec, OIIO::TypeDesc::FLOAT, img.rgb.data());
  std::vector<unsigned char> bytes(img.rgb.size());
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = srgb_byte(img.rgb[i]);
  write_atomically(path, spec, OIIO::TypeDesc::UINT8, bytes.data());
}

void write_exr_channels(const std::string& path, const Image& frame, bool rgb, const Channels& extra,
                        const ImageAttributes& attributes) {
  check_output_path(path);
  const Image* image = rgb ? &frame : nullptr;
  size_t pixels = size_t(frame.width) * size_t(frame.height), base = image ? 3 : 0, n = base + extra.names.size();
  OIIO::ImageSpec spec(frame.width, frame.height, int(n), OIIO::TypeDesc::FLOAT);
  set_frame(spec, frame, attributes);
  spec.channelnames.clear();
  if (image) spec.channelnames = {"R", "G", "B"};
  spec.channelnames.insert(spec.channelnames.end(), extra.names.begin(), extra.names.end());
  spec.alpha_channel = -1;
  spec.z_channel = -1;
  std::vector<float> data(pixels * n);
  for (size_t i = 0; i < pixels; ++i) {
    for (size_t c = 0; c < base; ++c) data[i * n + c] = image->rgb[3 * i + c];
    for (size_t c = 0; c < extra.names.size(); ++c) data[i * n + base + c] = extra.data[i * extra.names.size() + c];
  }
  write_atomically(path, spec, OIIO::TypeDesc::FLOAT, data.data());
}

Channels read_channels(const std::string& path, int* width, int* height) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path + ": cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  Channels ch;
  ch.names = spec.channelnames;
  ch.data.resize(size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, ch.data.data()))
    throw InputError(path + ": cannot read image: " + in->geterror());
  *width = spec.width;
  *height = spec.height;
  return ch;
}

const std::string* ImageFile::attribute(const std::string& name) const {
  for (const auto& [n, v] : attributes)
    if (n == name) return &v;
  return nullptr;
}

ImageFile read_image_file(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path + ": cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  ImageFile f;
  f.channels.names = spec.channelnames;
  f.channels.data.resize(size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, f.channels.data.data()))
    throw InputError(path + ": cannot read image: " + in->geterror());
  f.frame.width = spec.width, f.frame.height = spec.height;
  bool region = spec.x != 0 || spec.y != 0 || spec.full_width != spec.width || spec.full_height != spec.height;
  if (region) {
    f.frame.x0 = spec.x - spec.full_x, f.frame.y0 = spec.y - spec.full_y;
    f.frame.full_width = spec.full_width, f.frame.full_height = spec.full_height;
  }
  for (const OIIO::ParamValue& p : spec.extra_attribs)
    if (p.type() == OIIO::TypeDesc::STRING) f.attributes.emplace_back(p.name().string(), p.get_string());
  f.eight_bit = spec.format == OIIO::TypeDesc::UINT8;
  return f;
}

Image read_image(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path + ": cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  Image img;
  img.width = spec.width;
  img.height = spec.height;
  std::vector<float> all(size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels));
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data()))
    throw InputError(path + ": cannot read image: " + in->geterror());
  bool srgb = spec.format == OIIO::TypeDesc::UINT8;
  img.rgb.resize(3 * size_t(img.width) * size_t(img.height));
  for (size_t i = 0; i < img.rgb.size() / 3; ++i)
    for (int c = 0; c < 3; ++c) {
      float v = all[i * size_t(spec.nchannels) + size_t(std::min(c, spec.nchannels - 1))];
      img.rgb[3 * i + size_t(c)] = srgb ? srgb_decode(v) : v;
    }
  return img;
}

double image_rmse(const Image& a, const Image& b) {
  if (a.rgb.size() != b.rgb.size()) throw RuntimeError("image_rmse: the images differ in size");
  double sum = 0.0;
  for (size_t i = 0; i < a.rgb.size(); ++i) sum += double(a.rgb[i] - b.rgb[i]) * double(a.rgb[i] - b.rgb[i]);
  return std::sqrt(sum / double(std::max<size_t>(1, a.rgb.size())));
}

double share_of_pixels_differing(const Image& a, const Image& b, float tol) {
  if (a.rgb.size() != b.rgb.size()) throw RuntimeError("share_of_pixels_differing: the images differ in size");
  size_t n = size_t(a.width) * size_t(a.height), bad = 0;
  for (size_t i = 0; i < n; ++i) {
    bool differs = false;
    for (int c = 0; c < 3; ++c) {
      float ea = std::round(255.0f * srgb_encode(a.rgb[3 * i + c])) / 255.0f;
      float eb = std::round(255.0f * srgb_encode(b.rgb[3 * i + c])) / 255.0f;
      differs = differs || std::fabs(ea - eb) > tol + 1e-6f;
    }
    bad += differs;
  }
  return double(bad) / double(std::max<size_t>(1, n));
}

double max_abs_difference(const Image& a, const Image& b) {
  if (a.rgb.size() != b.rgb.size()) throw RuntimeError("max_abs_difference: the images differ in size");
  double m = 0.0;
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    double d = std::fabs(double(a.rgb[i]) - double(b.rgb[i]));
    if (std::isnan(d) && !(std::isnan(a.rgb[i]) && std::isnan(b.rgb[i]))) d = INFINITY;
    if (d > m) m = d;
  }
  return m;
}

}  // namespace raytree
