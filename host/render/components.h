// components.h - the parameter that renders one part of the rendering equation alone, split by
// the eye's first vertex x (cl/integrators/components.h): the camera family's and final
// gathering's. Each part is a build of its own (COMPONENTS=...).
#pragma once
#include "algorithms.h"

namespace caustic {

// direct: emission and direct light at x; specular: all seen through x's specular lobes;
// caustic: E D S+ L; indirect: light reflected diffusely again before x. The four add up to all.
#define CS_COMPONENTS(X) X(All, "all") X(Direct, "direct") X(Specular, "specular") X(Caustic, "caustic") X(Indirect, "indirect")
CS_CHOICES(Component, CS_COMPONENTS)

ParamSpec components_param();

}  // namespace caustic
