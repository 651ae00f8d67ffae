// view_keys.h: the keys raytree view's front ends pass to ViewControls::key (view_controls.h): printable ASCII as
// typed (Shift gives capitals), and these.
#pragma once

namespace raytree {

enum ViewKey {
  VKEY_UP = 0x100,
  VKEY_DOWN,
  VKEY_LEFT,
  VKEY_RIGHT,
  VKEY_PAGE_UP,
  VKEY_PAGE_DOWN,
  VKEY_ESCAPE,
  VKEY_TAB,
  VKEY_CTRL_S,
};

}  // namespace raytree
