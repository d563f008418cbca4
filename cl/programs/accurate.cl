/* accurate.cl - the program of pm_accurate and fg1 (host/render/integrators/accurate.cpp): the
   photon maps' stages, the precomputed irradiance and the final gather (cl/programs/camera.cl says
   why a program a family). */
#include "photon_map.cl"
#include "../photon/irradiance.h"
#include "../integrators/accurate.h"
