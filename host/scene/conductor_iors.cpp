// conductor_iors.cpp - the table of named conductors. The values are Mitsuba 3.9.1's own, as its
// RGB variants render them (measured spectra turned into sRGB triples): scripts/conductor-iors.py
// writes conductor_iors.inc from an installed Mitsuba and says where the data come from.
#include "conductor_iors.h"

#include <iterator>

namespace caustic {
namespace {
const ConductorIor kConductors[] = {
#include "conductor_iors.inc"
};
}  // namespace

const ConductorIor* find_conductor_ior(const std::string& name) {
    for (const auto& c : kConductors)
        if (name == c.name) return &c;
    return nullptr;
}

std::string conductor_ior_names() {
    std::string out;
    for (const auto& c : kConductors) out += (out.empty() ? "" : ", ") + std::string(c.name);
    return out;
}

}  // namespace caustic
