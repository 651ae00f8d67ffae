/* layout_probe: writes the device's sizes and field offsets of the shared types, in the order of
 * RT_LAYOUT_LIST (types.h), so tests can compare them with the host's. */
#include "types.h"

#define PROBE_SIZE(T) out[n++] = (uint)sizeof(T);
#define PROBE_OFFSET(T, f)                                          \
  {                                                                 \
    T probe_value;                                                  \
    out[n++] = (uint)((char*)&probe_value.f - (char*)&probe_value); \
  }

__kernel void layout_probe(__global uint* out) {
  if (get_global_id(0) != 0) return;
  uint n = 0;
  RT_LAYOUT_LIST(PROBE_SIZE, PROBE_OFFSET)
}
