// conductor_iors.h - Mitsuba 3's named conductors (`material="Au"` in a conductor or
// roughconductor): the complex index of refraction eta + i k of each, as RGB.
#pragma once

#include <string>

#include <glm/glm.hpp>

namespace caustic {

struct ConductorIor {
    const char* name;
    glm::vec3 eta, k;
};

// The named material, or nullptr for a name Mitsuba does not know (case matters, as in Mitsuba).
const ConductorIor* find_conductor_ior(const std::string& name);
// Every name, comma-separated, for an error message.
std::string conductor_ior_names();

}  // namespace caustic
