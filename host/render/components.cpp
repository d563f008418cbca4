#include "components.h"

namespace caustic {

ParamSpec components_param() {
    return choice_param("components", Component::All,
                        "render one part alone: direct (emission and direct light at x), specular (all seen through x's specular "
                        "lobes), caustic (E D S+ L), indirect (light reflected diffusely again before x); the four add up to all");
}

}  // namespace caustic
