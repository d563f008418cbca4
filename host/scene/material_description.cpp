#include "material_description.h"

#include <cstdio>

namespace caustic {

namespace {

std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", v);
    return b;
}

std::string colour(const glm::vec3& c) {
    if (c.x == c.y && c.y == c.z) return num(c.x);
    return "(" + num(c.x) + ", " + num(c.y) + ", " + num(c.z) + ")";
}

// "name value", or "name textured" where a texture gives it
std::string param(const char* name, const glm::vec3& value, int texture) {
    return std::string(name) + " " + (texture >= 0 ? std::string("textured") : colour(value));
}

std::string roughness(const SceneMaterial& m) {
    std::string d = m.distribution == SceneMaterial::GGX ? "ggx" : "beckmann";
    if (!m.anisotropic()) return d + ", alpha " + (m.alpha_texture >= 0 ? std::string("textured") : num(m.alpha));
    return d + ", alpha_u " + (m.alpha_texture >= 0 ? std::string("textured") : num(m.alpha)) + ", alpha_v " +
           (m.alpha_v_texture >= 0 ? std::string("textured") : num(m.alpha_v));
}

std::string conductor_ior(const SceneMaterial& m) {
    if (!m.complex_ior) return "perfect mirror";
    if (!m.conductor_name.empty()) return m.conductor_name;
    return param("eta", m.eta, m.eta_texture) + ", " + param("k", m.k, m.k_texture);
}

std::string iors(const SceneMaterial& m) { return "int_ior " + num(m.int_ior) + ", ext_ior " + num(m.ext_ior); }

}  // namespace

std::string describe_material(const SceneMaterial& m) {
    std::string out;
    switch (m.type) {
    case SceneMaterial::Diffuse: out = "diffuse, " + param("reflectance", m.diffuse, m.reflectance_texture); break;
    case SceneMaterial::Conductor: out = "conductor " + conductor_ior(m); break;
    case SceneMaterial::RoughConductor: out = "roughconductor " + conductor_ior(m) + ", " + roughness(m); break;
    case SceneMaterial::Dielectric: out = "dielectric, " + iors(m); break;
    case SceneMaterial::ThinDielectric: out = "thindielectric, " + iors(m); break;
    case SceneMaterial::RoughDielectric: out = "roughdielectric, " + iors(m) + ", " + roughness(m); break;
    case SceneMaterial::Plastic:
        out = "plastic, " + param("diffuse_reflectance", m.diffuse, m.reflectance_texture) + ", " + iors(m) + (m.nonlinear ? ", nonlinear" : "");
        break;
    case SceneMaterial::RoughPlastic:
        out = "roughplastic, " + param("diffuse_reflectance", m.diffuse, m.reflectance_texture) + ", " + iors(m) + ", " + roughness(m) +
              (m.nonlinear ? ", nonlinear" : "");
        break;
    case SceneMaterial::Principled: {
        out = "principled, " + param("base_color", m.diffuse, m.reflectance_texture) + ", eta " + num(m.int_ior);
        // the parameters away from their defaults (roughness 0.5, the others 0)
        for (int i = 0; i < SceneMaterial::kPrincipledParams; ++i)
            if (m.principled_texture[i] >= 0 || m.principled[i] != (i == 0 ? 0.5f : 0.0f))
                out += std::string(", ") + kPrincipledParamNames[i] + " " + (m.principled_texture[i] >= 0 ? "textured" : num(m.principled[i]));
        break;
    }
    case SceneMaterial::Mixture:
        out = "mixture, diffuse " + colour(m.diffuse) + ", reflect " + colour(m.specular) + ", transmit " + colour(m.transmit);
        break;
    }
    if ((m.type == SceneMaterial::Conductor || m.type == SceneMaterial::RoughConductor || m.type == SceneMaterial::Dielectric ||
         m.type == SceneMaterial::Plastic || m.type == SceneMaterial::RoughPlastic ||
         m.type == SceneMaterial::ThinDielectric || m.type == SceneMaterial::RoughDielectric) &&
        (m.specular != glm::vec3(1.0f) || m.specular_texture >= 0))
        out += ", " + param("specular_reflectance", m.specular, m.specular_texture);
    if ((m.type == SceneMaterial::Dielectric || m.type == SceneMaterial::ThinDielectric || m.type == SceneMaterial::RoughDielectric) &&
        (m.transmit != glm::vec3(1.0f) || m.transmit_texture >= 0))
        out += ", " + param("specular_transmittance", m.transmit, m.transmit_texture);
    if (m.twosided) out = "twosided " + out;
    if (m.normal_texture >= 0) out += m.bump ? "; under a bumpmap" : "; under a normalmap";
    if (m.masked()) out += "; under a mask (opacity " + (m.opacity_texture >= 0 ? std::string("textured") : num(m.opacity)) + ")";
    if (!m.origin.empty()) out += " (" + m.origin + ")";
    return out;
}

}  // namespace caustic
