// embree_device.cpp: see embree_device.h.
#include "bvh/embree_device.h"

#include "util/errors.h"

namespace raytree {

static const char* embree_error_name(RTCError e) {
  switch (e) {
    case RTC_ERROR_NONE:
      return "RTC_ERROR_NONE";
    case RTC_ERROR_UNKNOWN:
      return "RTC_ERROR_UNKNOWN";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "RTC_ERROR_INVALID_ARGUMENT";
    case RTC_ERROR_INVALID_OPERATION:
      return "RTC_ERROR_INVALID_OPERATION";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "RTC_ERROR_OUT_OF_MEMORY";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "RTC_ERROR_UNSUPPORTED_CPU";
    case RTC_ERROR_CANCELLED:
      return "RTC_ERROR_CANCELLED";
  }
  return "unknown Embree error";
}

EmbreeDevice::EmbreeDevice() {
  device_ = rtcNewDevice(nullptr);
  if (!device_)
    throw RuntimeError(std::string("rtcNewDevice failed: ") + embree_error_name(rtcGetDeviceError(nullptr)));
  rtcSetDeviceErrorFunction(
      device_,
      [](void* user, RTCError code, const char* str) {
        std::string& err = *static_cast<std::string*>(user);
        if (err.empty()) err = std::string(embree_error_name(code)) + (str ? std::string(": ") + str : "");
      },
      &error_);
}

EmbreeDevice::~EmbreeDevice() { rtcReleaseDevice(device_); }

void EmbreeDevice::check(const char* what) const {
  if (error_.empty()) return;
  std::string e = error_;
  error_.clear();
  throw RuntimeError(std::string("Embree error in ") + what + ": " + e);
}

}  // namespace raytree
