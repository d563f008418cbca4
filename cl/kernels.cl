/* kernels.cl - the render program: every entry point a render launches, as each family's file
   holds them. The host prepends the backend's prelude and the feature -D flags; each included
   file includes what it uses, in any order. The tests' probes (probes.cl) and the ray benchmark
   (bench_rays.cl) are programs of their own. */

/* shared stages: the film, the prefix sum, photon maps (tracing, the grid), the eye pass and the
   density estimate of every photon mapper, the precomputed irradiance */
#include "film.h"
#include "util/scan.h"
#include "photon/trace_path.h"
#include "photon/grid.h"
#include "photon/eye_pass.h"
#include "photon/estimate.h"
#include "photon/irradiance.h"

/* the families (host/render/integrators/): pm, pm_direct and pppm need nothing beyond the shared
   stages */
#include "integrators/camera.h"
#include "integrators/accurate.h"
#include "integrators/progressive.h"
#include "integrators/ptracer.h"
