/* photon_map.cl - the program of pm, pm_direct (host/render/integrators/photon_map.cpp) and pppm
   (pppm.cpp): photon tracing, the grid's build (its prefix sum), the eye pass and the density
   estimate (cl/programs/camera.cl says why a program a family). */
#include "../film.h"
#include "../util/scan.h"
#include "../photon/trace_path.h"
#include "../photon/grid.h"
#include "../photon/eye_pass.h"
#include "../photon/estimate.h"
