// embree_device.h: an Embree device set up as Embree's tutorials do: the error callback is the first thing
// installed, and errors become RuntimeErrors naming the Embree call that failed.
#pragma once

#include <embree3/rtcore.h>
#include <string>

namespace raytree {

class EmbreeDevice {
 public:
  EmbreeDevice();
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;
  RTCDevice get() const { return device_; }
  // Throws RuntimeError if Embree reported an error since the last check, naming `what`.
  void check(const char* what) const;

 private:
  RTCDevice device_ = nullptr;
  mutable std::string error_;
};

}  // namespace raytree
