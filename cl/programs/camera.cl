/* camera.cl - the program of the camera family (whitted, path: host/render/integrators/camera.cpp):
   its entry point, the BVH heat map and the film's fold. Each family's program holds only the
   entry points its integrators launch, so a render compiles no other algorithm's code (NVRTC took
   1.7 s for this one against 22 s for every family's, docs/benchmarks.md); cl/kernels.cl holds
   them all, for the tests. */
#include "../film.h"
#include "../integrators/camera.h"
