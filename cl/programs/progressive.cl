/* progressive.cl - the program of ppm and sppm (host/render/integrators/progressive.cpp): the eye
   pass, the grid over the hit points, the photon passes and their fold; a photon map's trace and
   build for structure=brute_hitpoints (cl/programs/camera.cl says why a program a family). */
#include "../film.h"
#include "../util/scan.h"
#include "../photon/trace_path.h"
#include "../photon/grid.h"
#include "../photon/eye_pass.h"
#include "../integrators/progressive.h"
