/* ptracer.cl - the program of the light tracer (host/render/integrators/ptracer.cpp): its paths
   and the light film's fold (cl/programs/camera.cl says why a program a family). */
#include "../integrators/ptracer.h"
