// view.cpp: see view.h. The viewer's defaults: the render options of the command line, refined to --spp (else
// the scene's samples if it has more than one, else 16 jittered ones).
#include "app/view/view.h"

#include <cstdio>
#include <cstdlib>

#include "app/view/view_controls.h"
#include "util/errors.h"

namespace raytree {

int run_view(Scene scene, ViewArgs a) {
  RenderOptions& o = a.render;
  if (o.adaptive.on)
    throw InputError("raytree view refines a grid of samples: use --aa regular or jittered, not adaptive");
  if (o.spp == 0 && scene.sampling.spp <= 1) {
    o.spp = 16;
    if (o.sampling < 0) o.sampling = int(SAMPLING_JITTERED);
  }
  render_spp(scene, o);  // InputError now for a bad count
  if (filter_gathers(render_filter(scene, o)))
    std::fprintf(stderr,
                 "raytree view: shows the box filter (each pixel the mean of its own samples); the scene's or "
                 "--filter's filter applies to raytree render\n");
  if (const char* t = std::getenv("RAYTREE_VIEW_TIMINGS"); t && *t && std::string(t) != "0") a.timings = true;
  ViewOptions vo;
  vo.render = o;
  vo.backend = a.backend;
  ViewUiOptions ui;
  ui.aovs = a.aovs;
  ui.save_path = a.save_path;
  if (a.terminal) return run_view_terminal(std::move(scene), std::move(vo), ui, a);
  return run_view_window(std::move(scene), std::move(vo), ui, a);
}

}  // namespace raytree
