/* film.cl - the fixed-point film of a render over several devices (host/render/unit_render.h):
   a worker folds each finished unit into it on its device. A program of its own, a few kernels,
   built beside the family's by every worker. */
#include "../film.h"
