// api_cast.cpp: raytree_api_cast SCENE RAYS BACKEND DEVICE RUNS: casts the rays of RAYS (6 float32 per ray: origin,
// direction) at SCENE through the public C++ API alone (include/raytree/raytree.h), once to warm up (device session,
// kernels, BVH) and then RUNS times, and prints one line "cxx BACKEND N MEDIAN_MS MRAYS_PER_S": the baseline that
// bench/python_cast.py holds scene.cast from Python against (README.md, "Benchmarks").
#include <raytree/raytree.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

int main(int argc, char** argv) try {
  namespace rt = raytree::api;
  if (argc != 6) {
    std::fprintf(stderr, "usage: raytree_api_cast SCENE RAYS BACKEND DEVICE RUNS\n");
    return 2;
  }
  rt::Scene scene = rt::Scene::load(argv[1]);
  std::ifstream in(argv[2], std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  size_t n = bytes.size() / 24;
  std::vector<float> o(3 * n), d(3 * n);
  const float* f = reinterpret_cast<const float*>(bytes.data());
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) o[3 * i + k] = f[6 * i + k], d[3 * i + k] = f[6 * i + 3 + k];
  rt::CastSettings cs;
  cs.backend = argv[3];
  cs.device = argv[4];
  std::vector<float> t(n), u(n), v(n);
  std::vector<int32_t> prim(n), obj(n);
  rt::HitArrays out{t.data(), prim.data(), obj.data(), u.data(), v.data()};
  scene.cast(o.data(), d.data(), n, out, cs);
  std::vector<double> ms;
  for (int r = 0; r < std::max(1, std::atoi(argv[5])); ++r) {
    auto t0 = std::chrono::steady_clock::now();
    scene.cast(o.data(), d.data(), n, out, cs);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  double median = ms[ms.size() / 2];
  std::printf("cxx %s %zu %.3f %.3f\n", argv[3], n, median, double(n) / (median * 1e3));
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "raytree_api_cast: %s\n", e.what());
  return raytree::api::exit_code(e);
}
