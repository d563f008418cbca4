/* kernels.cl - every family's program in one: what the tests build (their probes of the shared
   stages, the NVRTC check). A render builds its family's program alone (cl/programs/, named by
   the algorithm's registry entry), so that it compiles none of the other families' code. The host
   prepends the backend's prelude and the feature -D flags; each included file includes what it
   uses, in any order. The tests' probes (probes.cl) and the ray benchmark (bench_rays.cl) are
   programs of their own. */
#include "programs/camera.cl"
#include "programs/ptracer.cl"
#include "programs/photon_map.cl"
#include "programs/accurate.cl"
#include "programs/progressive.cl"
