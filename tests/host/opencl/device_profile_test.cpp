// device_profile_test.cpp: the device profile (host/opencl/device_profile.h) on the test device: a choice per
// property, a measurement cached once, options that override it, work-group sizes that change no pixel; and the
// refusal of known driver faults (rusticl before 23) on devices described by hand.
#include <gtest/gtest.h>

#include <filesystem>

#include "opencl/device_profile.h"
#include "opencl/kernels.h"
#include "opencl/render_opencl.h"
#include "test_util.h"

namespace raytree {
namespace {

DeviceInfo described(const char* platform, const char* driver) {
  DeviceInfo d;
  d.platform_name = platform;
  d.name = "llvmpipe (LLVM 15.0.6, 256 bits)";
  d.driver = driver;
  return d;
}

TEST(DeviceProfile, RefusesTheKnownFaultsOfRusticlBefore23Only) {
  DeviceInfo old = described("rusticl", "22.3.6");
  EXPECT_EQ(known_driver_fault(old, FEATURE_TRIANGLES | FEATURE_REFLECTION, false), "");
  std::string refraction = known_driver_fault(old, FEATURE_REFRACTION, false);
  EXPECT_NE(refraction.find("'llvmpipe (LLVM 15.0.6, 256 bits)' (rusticl 22.3.6) gets refraction wrong"),
            std::string::npos)
      << refraction;
  EXPECT_NE(refraction.find("README.md, \"Devices\""), std::string::npos) << refraction;
  EXPECT_NE(known_driver_fault(old, 0, true).find("image textures"), std::string::npos);
  EXPECT_NE(known_driver_fault(old, 0, false, true).find("packets"), std::string::npos);
  EXPECT_EQ(known_driver_fault(described("rusticl", "23.1.0"), FEATURE_REFRACTION, true, true), "");
  EXPECT_EQ(known_driver_fault(described("Portable Computing Language", "3.1"), FEATURE_ALL, true, true), "");
}

TEST(DeviceProfile, ChoosesByTypeMeasuresCpusOnceAndCachesIt) {
  OpenClSession cl("");
  DeviceProfile p = device_profile(cl);
  if (cl.device.is_gpu) {
    EXPECT_FALSE(p.packets);
    EXPECT_NE(p.traversal_from.find("rule"), std::string::npos);
    EXPECT_EQ(p.item_group, 128u);
  } else {
    EXPECT_EQ(p.item_group, 64u);
    EXPECT_TRUE(p.traversal_from.find("measured") == 0 || p.traversal_from.find("cached measurement") == 0)
        << p.traversal_from;
    EXPECT_GT(p.single_mrays, 0.0);
    EXPECT_GT(p.packet_mrays, 0.0);
    EXPECT_EQ(p.packets, !(p.single_mrays > 1.2 * p.packet_mrays));  // single rays only when clearly faster
    bool cached = false;
    const char* xdg = std::getenv("XDG_CACHE_HOME");
    ASSERT_NE(xdg, nullptr);
    for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(xdg) / "raytree"))
      cached = cached || e.path().filename().string().rfind("profile-", 0) == 0;
    EXPECT_TRUE(cached) << "no profile-*.txt in " << xdg << "/raytree";
    DeviceProfile again = device_profile(cl);  // the same process: the same answer, not a new measurement
    EXPECT_EQ(again.packets, p.packets);
    EXPECT_EQ(again.single_mrays, p.single_mrays);
  }
  EXPECT_EQ(p.batch_rays, size_t(1) << 20);
  DeviceChoices c;
  c.traversal = Traversal::single;
  c.work_group = 32;
  DeviceProfile o = device_profile(cl, c);
  EXPECT_FALSE(o.packets);
  EXPECT_EQ(o.item_group, 32u);
  EXPECT_EQ(o.traversal_from, "option");
  EXPECT_EQ(o.group_from, "option");
}

TEST(DeviceProfile, WorkGroupSizesSetTheLaunchesAndChangeNoPixel) {
  OpenClSession cl("");
  KernelVariant v;
  Kernels k(cl, v, true, {Stage::cast_rays, Stage::compact_rays});
  k.set_work_groups(32, 4);
  EXPECT_EQ(k.local_size(Kernel::cast_rays), 32u);
  EXPECT_EQ(k.local_size(Kernel::cast_rays_packet), 4u);
  EXPECT_EQ(k.local_size(Kernel::count_tiles), size_t(SCAN_GROUP));  // sized by its local arrays

  Scene s = test::load_render_ready(std::string(RAYTREE_SCENES) + "/showcase.json");
  RenderOptions o;
  o.width = 64;
  o.height = 48;
  Image a = render_opencl(s, o);
  o.choices.work_group = 16;
  Image b = render_opencl(s, o);
  EXPECT_EQ(a.rgb, b.rgb);
  o.choices.traversal = Traversal::single;
  o.choices.work_group = 0;
  Image c = render_opencl(s, o);
  EXPECT_LE(share_of_pixels_differing(a, c), 0.001);
}

}  // namespace
}  // namespace raytree
