// material_description.h - a material in words, as the file gave it after caustic read it: its
// type and wrappers and the parameters that matter (what the preview's overlay shows for the
// surface under the cursor, so that a user sees what a file's BSDF became).
#pragma once
#include <string>

#include "scene.h"

namespace caustic {

// e.g. "roughconductor Al, beckmann, alpha_u 0.05, alpha_v 0.35 (scenes/anisotropic.xml:104)"
std::string describe_material(const SceneMaterial& m);

}  // namespace caustic
