// image_io.cpp: see image_io.h.
#include "image_io.h"

#include <OpenImageIO/imageio.h>
#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "errors.h"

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
}

void write_image(const std::string& path, const Image& img) {
  check_output_path(path);
  bool png = lower_ext(path) == ".png";
  fs::path target(path);
  fs::path tmp = target.parent_path() / ("." + target.stem().string() + ".tmp" + std::to_string(::getpid()) + target.extension().string());
  auto out = OIIO::ImageOutput::create(tmp.string());
  if (!out) throw RuntimeError(path + ": cannot write image: " + OIIO::geterror());
  OIIO::ImageSpec spec(img.width, img.height, 3, png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  std::vector<unsigned char> bytes;
  const void* data = img.rgb.data();
  if (png) {
    bytes.resize(img.rgb.size());
    for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = (unsigned char)std::lround(255.0f * srgb_encode(img.rgb[i]));
    data = bytes.data();
  }
  bool ok = out->open(tmp.string(), spec) && out->write_image(png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT, data) && out->close();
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

}  // namespace raytree
