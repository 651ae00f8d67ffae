// part.cpp: see part.h.
#include "render/part.h"

#include <OpenImageIO/hash.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <ostream>
#include <set>

#include "render/gbuffer.h"
#include "util/errors.h"

namespace raytree {
namespace {

// Fingerprints of byte ranges, chained in order.
class Fingerprint {
 public:
  void add(const void* data, size_t bytes) {
    uint64_t f = OIIO::farmhash::Fingerprint64(static_cast<const char*>(data), bytes);
    words_.push_back(f);
  }
  template <class T>
  void add_vector(const std::vector<T>& v) {
    add(v.data(), v.size() * sizeof(T));
  }
  template <class T>
  void add_value(const T& v) {
    add(&v, sizeof v);
  }
  std::string hex() const {
    uint64_t f = OIIO::farmhash::Fingerprint64(reinterpret_cast<const char*>(words_.data()), words_.size() * 8);
    char s[17];
    std::snprintf(s, sizeof s, "%016llx", (unsigned long long)f);
    return s;
  }

 private:
  std::vector<uint64_t> words_;
};

std::string g9(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.9g", v);
  return s;
}

const char* filter_name(uint type) {
  return type == FILTER_TENT ? "tent" : type == FILTER_GAUSSIAN ? "gaussian" : "box";
}

std::string lower_ext(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = char(std::tolower((unsigned char)c));
  return e;
}

const std::string& required(const ImageFile& f, const std::string& path, const char* name) {
  const std::string* v = f.attribute(name);
  if (!v)
    throw InputError(path + ": not a part of a raytree render (no " + name +
                     " attribute; parts are the EXRs of raytree render --region or --tile)");
  return *v;
}

struct Part {
  std::string path;
  ImageFile file;
  PixelRect rect;
};

// "a, b, c" of up to `most` numbers, then "and N more".
std::string list_numbers(const std::vector<int>& v, size_t most = 20) {
  std::string s;
  for (size_t i = 0; i < v.size() && i < most; ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  if (v.size() > most) s += " and " + std::to_string(v.size() - most) + " more";
  return s;
}

// What is missing, for the error: the tiles no part is (when every part is a --tile part of the same plan), and the
// pixels no part holds.
std::string describe_missing(const std::vector<Part>& parts, const std::vector<int>& owner, int w, int h) {
  size_t count = 0;
  PixelRect box{w, h, 0, 0};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (owner[size_t(y) * size_t(w) + size_t(x)] < 0) {
        ++count;
        box.x0 = std::min(box.x0, x), box.y0 = std::min(box.y0, y);
        box.x1 = std::max(box.x1, x + 1), box.y1 = std::max(box.y1, y + 1);
      }
  std::string msg = std::to_string(count) + " of " + std::to_string(size_t(w) * size_t(h)) +
                    " pixels are in no part (all within " + format_rect(box) + ")";
  int n = -1;
  std::set<int> present;
  for (const Part& p : parts) {
    const std::string* t = p.file.attribute("raytree:tile");
    TileIndex ti;
    char slash = 0, rest = 0;
    if (!t || std::sscanf(t->c_str(), "%d%c%d%c", &ti.index, &slash, &ti.count, &rest) != 3 ||
        (n >= 0 && ti.count != n))
      return msg;
    n = ti.count;
    present.insert(ti.index);
  }
  std::vector<int> missing;
  for (int i = 0; i < n; ++i)
    if (!present.count(i)) missing.push_back(i);
  if (missing.empty()) return msg;
  return "missing tile" + std::string(missing.size() > 1 ? "s " : " ") + list_numbers(missing) + " of " +
         std::to_string(n) + " (render each with --tile I/" + std::to_string(n) + "): " + msg;
}

}  // namespace

std::string scene_hash(const Scene& s) {
  Fingerprint f;
  f.add_vector(s.triangles);
  f.add_vector(s.triangle_attributes);
  f.add_vector(s.spheres);
  f.add_vector(s.planes);
  f.add_vector(s.sdf_objects);
  f.add_vector(s.sdf_nodes);
  f.add_vector(s.materials);
  f.add_vector(s.lights);
  for (const TextureImage& t : s.textures) {
    f.add_value(t.width), f.add_value(t.height);
    f.add_vector(t.texels);
  }
  const CameraSpec& c = s.camera;
  double camera[] = {c.position.x,
                     c.position.y,
                     c.position.z,
                     c.look_at.x,
                     c.look_at.y,
                     c.look_at.z,
                     c.up.x,
                     c.up.y,
                     c.up.z,
                     c.fov_deg,
                     double(c.width),
                     double(c.height),
                     c.frame_half_extent.x,
                     c.frame_half_extent.y,
                     c.frame_half_extent.z};
  f.add_value(camera);
  double rest[] = {s.background.x,
                   s.background.y,
                   s.background.z,
                   s.ambient.x,
                   s.ambient.y,
                   s.ambient.z,
                   double(s.ray_tree.max_depth),
                   s.ray_tree.min_weight,
                   double(s.ray_tree.transmissive_shadows),
                   double(s.sampling.spp),
                   double(s.sampling.mode),
                   double(s.sampling.filter),
                   s.sampling.filter_radius,
                   s.sampling.filter_sigma,
                   s.origin.x,
                   s.origin.y,
                   s.origin.z};
  f.add_value(rest);
  return f.hex();
}

std::string scene_settings(const Scene& scene, const RenderOptions& o) {
  SceneConstants sc = render_constants(scene, o);
  std::string s = "depth=" + std::to_string(sc.max_depth) + " min_weight=" + g9(render_min_weight(scene, o));
  const AdaptiveSampling& a = o.adaptive;
  if (a.on) {
    s += " aa=adaptive threshold=" + g9(a.threshold) + " aa_depth=" + std::to_string(a.depth) +
         " cap=" + std::to_string(a.max_samples) + " centre=" + std::to_string(a.centre) +
         " neighbours=" + std::to_string(a.neighbours) + " contrast=" + (a.perceptual ? "display" : "linear");
  } else {
    s += " spp=" + std::to_string(render_spp(scene, o)) +
         " aa=" + (render_sampling(scene, o) == SAMPLING_JITTERED ? "jittered" : "regular");
  }
  Filter f = render_filter(scene, o);
  s += std::string(" filter=") + filter_name(f.type) + " radius=" + g9(f.radius);
  if (f.type == FILTER_GAUSSIAN) s += " alpha=" + g9(f.alpha);
  s += " light_samples=";
  std::vector<Light> lights = render_lights(scene, o);
  for (size_t j = 0; j < lights.size(); ++j) s += (j ? "," : "") + std::to_string(lights[j].samples);
  if (lights.empty()) s += "none";
  s += std::string(" texture_filter=") + (o.ray_cones ? "cone" : "none");
  s += std::string(" precision=") + (o.double_precision ? "double" : "float");
  s += std::string(" intersect=") + (o.naive_intersection ? "naive" : "robust");
  return s;
}

ImageAttributes part_attributes(const Scene& scene, const RenderOptions& o, const TileIndex& tile,
                                const std::string& backend, const std::string& device) {
  auto [w, h] = render_size(scene, o);
  ImageAttributes a = {{"raytree:scene_hash", scene_hash(scene)},
                       {"raytree:image", std::to_string(w) + "x" + std::to_string(h)},
                       {"raytree:settings", scene_settings(scene, o)},
                       {"raytree:region", format_rect(render_region(scene, o))}};
  if (tile.count > 0) a.push_back({"raytree:tile", std::to_string(tile.index) + "/" + std::to_string(tile.count)});
  a.push_back({"raytree:scene", scene.path});
  a.push_back({"raytree:backend", backend});
  a.push_back({"raytree:device", device});
  return a;
}

bool part_matches(const std::string& path, const ImageAttributes& attributes, std::string* why) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    *why = "no file";
    return false;
  }
  ImageFile f;
  try {
    f = read_image_file(path);
  } catch (const std::exception& e) {
    *why = e.what();
    return false;
  }
  for (const char* name : {"raytree:scene_hash", "raytree:image", "raytree:settings", "raytree:region"}) {
    const std::string* have = f.attribute(name);
    std::string want;
    for (const auto& [n, v] : attributes)
      if (n == name) want = v;
    if (!have || *have != want) {
      *why = std::string(name) + " is " + (have ? "'" + *have + "'" : "missing") + ", not '" + want + "'";
      return false;
    }
  }
  return true;
}

void merge_parts(const std::vector<std::string>& paths, const std::string& out, std::ostream& log) {
  check_output_path(out);
  if (paths.empty()) throw InputError("merge: no parts given");
  std::vector<Part> parts;
  for (const std::string& p : paths) {
    if (lower_ext(p) != ".exr")
      throw InputError(p + ": parts are EXR files (they carry their region and the render's settings)");
    Part part{p, read_image_file(p), {}};
    const ImageFile& f = part.file;
    part.rect = {f.frame.x0, f.frame.y0, f.frame.x0 + f.frame.width, f.frame.y0 + f.frame.height};
    for (const char* name : {"raytree:scene_hash", "raytree:image", "raytree:settings"}) required(f, p, name);
    parts.push_back(std::move(part));
  }
  const Part& first = parts.front();
  int w = 0, h = 0;
  char x = 0, rest = 0;
  const std::string& size = required(first.file, first.path, "raytree:image");
  if (std::sscanf(size.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || x != 'x' || w < 1 || h < 1)
    throw InputError(first.path + ": raytree:image '" + size + "' is not WxH");
  const std::vector<std::string>& names = first.file.channels.names;
  if (names.size() < 3 || names[0] != "R" || names[1] != "G" || names[2] != "B")
    throw InputError(first.path + ": a part's first channels are R, G, B");
  for (const Part& p : parts) {
    for (const char* name : {"raytree:scene_hash", "raytree:image", "raytree:settings"}) {
      const std::string &a = required(p.file, p.path, name), &b = required(first.file, first.path, name);
      if (a != b)
        throw InputError(p.path + ": not a part of the same render as " + first.path + ": its " + name + " is '" + a +
                         "', not '" + b + "'");
    }
    if (p.file.channels.names != names) throw InputError(p.path + ": its channels differ from those of " + first.path);
    int fw = p.file.frame.is_region() ? p.file.frame.full_width : p.file.frame.width;
    int fh = p.file.frame.is_region() ? p.file.frame.full_height : p.file.frame.height;
    if (fw != w || fh != h || p.rect.x0 < 0 || p.rect.y0 < 0 || p.rect.x1 > w || p.rect.y1 > h)
      throw InputError(p.path + ": its data window " + format_rect(p.rect) + " in a " + std::to_string(fw) + "x" +
                       std::to_string(fh) + " display window is not inside the " + size + " image");
  }
  size_t nc = names.size();
  std::vector<float> data(size_t(w) * size_t(h) * nc, 0.0f);
  std::vector<int> owner(size_t(w) * size_t(h), -1);
  for (size_t k = 0; k < parts.size(); ++k) {
    const Part& p = parts[k];
    for (int y = p.rect.y0; y < p.rect.y1; ++y)
      for (int px = p.rect.x0; px < p.rect.x1; ++px) {
        size_t i = size_t(y) * size_t(w) + size_t(px);
        const float* src =
            &p.file.channels.data[(size_t(y - p.rect.y0) * size_t(p.rect.width()) + size_t(px - p.rect.x0)) * nc];
        float* dst = &data[i * nc];
        if (owner[i] >= 0) {
          if (std::memcmp(src, dst, nc * sizeof(float)) != 0) {
            size_t c = 0;
            while (std::memcmp(&src[c], &dst[c], sizeof(float)) == 0) ++c;
            throw InputError(p.path + " and " + parts[size_t(owner[i])].path + " both hold pixel (" +
                             std::to_string(px) + ", " + std::to_string(y) + ") with different values (" + names[c] +
                             ": " + g9(src[c]) + " and " + g9(dst[c]) + ")");
          }
          continue;
        }
        std::memcpy(dst, src, nc * sizeof(float));
        owner[i] = int(k);
      }
    log << "part " << p.path << ": " << format_rect(p.rect);
    if (const std::string* t = p.file.attribute("raytree:tile")) log << ", tile " << *t;
    if (const std::string* d = p.file.attribute("raytree:device")) log << ", " << *d;
    log << "\n";
  }
  if (std::find(owner.begin(), owner.end(), -1) != owner.end())
    throw InputError("merge: " + describe_missing(parts, owner, w, h));

  Image img;
  img.width = w, img.height = h;
  img.rgb.resize(size_t(w) * size_t(h) * 3);
  Channels extra;
  extra.names.assign(names.begin() + 3, names.end());
  extra.data.reserve(size_t(w) * size_t(h) * (nc - 3));
  for (size_t i = 0; i < owner.size(); ++i) {
    for (int c = 0; c < 3; ++c) img.rgb[3 * i + size_t(c)] = data[i * nc + size_t(c)];
    extra.data.insert(extra.data.end(), data.begin() + long(i * nc + 3), data.begin() + long((i + 1) * nc));
  }
  if (extra.names.empty()) {
    write_image(out, img);
  } else if (lower_ext(out) == ".exr") {
    write_exr_channels(out, img, true, extra);
  } else {
    // The AOV channels go beside a PNG or HDR, one EXR per AOV, as render writes them.
    std::map<std::string, std::vector<size_t>> by_aov;
    std::vector<std::string> order;
    for (size_t c = 0; c < extra.names.size(); ++c) {
      std::string aov = aov_name_of_channel(extra.names[c]);
      if (aov.empty()) throw InputError(first.path + ": channel '" + extra.names[c] + "' is not an AOV's");
      if (!by_aov.count(aov)) order.push_back(aov);
      by_aov[aov].push_back(c);
    }
    write_image(out, img);
    for (const std::string& aov : order) {
      Channels ch;
      for (size_t c : by_aov[aov]) ch.names.push_back(extra.names[c]);
      ch.data.reserve(owner.size() * ch.names.size());
      for (size_t i = 0; i < owner.size(); ++i)
        for (size_t c : by_aov[aov]) ch.data.push_back(extra.data[i * extra.names.size() + c]);
      write_exr_channels(aov_path(out, aov), img, false, ch);
    }
  }
  log << "merged " << parts.size() << " part" << (parts.size() == 1 ? "" : "s") << " into " << out << " (" << w << "x"
      << h << ", " << nc << " channels)\n";
}

}  // namespace raytree
