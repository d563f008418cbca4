// features.cpp - the scene analysis that decides which kernel code and which passes a scene needs.
#include "gpu_scene.h"

namespace caustic {

static const char* kFeatureNames[FEATURE_COUNT] = {"DIELECTRIC", "CONDUCTOR", "MIXTURE", "AREA_LIGHT", "DELTA_LIGHT",
                                                   "ENV_LIGHT", "THINLENS", "ANALYTIC", "VERTEX_NORMALS", "ROUGH",
                                                   "TEXTURES", "NORMAL_MAPS", "MASKS", "INSTANCES", "BECKMANN",
                                                   "ANISOTROPIC", "ENVMAP", "PLASTIC", "PRINCIPLED"};

uint32_t analyse_features(const Scene& scene) {
    uint32_t m = 0;
    std::vector<bool> used(scene.materials.size(), false);
    for (const auto& s : scene.shapes) {
        used[s.material] = true;
        if (s.emitter) m |= FEATURE_AREA_LIGHT;
        if (s.emitter && s.radiance_texture >= 0) m |= FEATURE_TEXTURES;
        if (s.kind != SceneShape::Mesh) m |= FEATURE_ANALYTIC;
        if (s.kind == SceneShape::Mesh && !s.normals.empty()) m |= FEATURE_VERTEX_NORMALS;
    }
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        if (!used[i]) continue;
        const auto& mat = scene.materials[i];
        if (mat.reads_uvs()) m |= FEATURE_TEXTURES;
        if (mat.rough() && mat.distribution == SceneMaterial::Beckmann) m |= FEATURE_BECKMANN;
        if (mat.anisotropic()) m |= FEATURE_ANISOTROPIC;
        if (mat.normal_texture >= 0) m |= FEATURE_NORMAL_MAPS;
        if (mat.masked()) m |= FEATURE_MASKS;
        switch (mat.type) {
        case SceneMaterial::Conductor: m |= FEATURE_CONDUCTOR; break;
        // the rough ones are their smooth counterparts where an integrator treats them so (whitted)
        case SceneMaterial::RoughConductor: m |= FEATURE_CONDUCTOR | FEATURE_ROUGH; break;
        case SceneMaterial::RoughDielectric: m |= FEATURE_DIELECTRIC | FEATURE_ROUGH; break;
        // the coat's reflection is a specular lobe beside the diffuse base (FEATURE_SPECULAR_ANY)
        case SceneMaterial::Plastic: m |= FEATURE_PLASTIC; break;
        case SceneMaterial::RoughPlastic: m |= FEATURE_PLASTIC | FEATURE_ROUGH; break;
        case SceneMaterial::Principled: m |= FEATURE_PRINCIPLED | FEATURE_ROUGH; break;
        case SceneMaterial::Dielectric:
        case SceneMaterial::ThinDielectric: m |= FEATURE_DIELECTRIC; break;
        case SceneMaterial::Mixture:
            m |= FEATURE_MIXTURE;
            if (glm::length(mat.specular) > 0) m |= FEATURE_CONDUCTOR;
            if (glm::length(mat.transmit) > 0) m |= FEATURE_DIELECTRIC;
            break;
        default: break;
        }
    }
    if (!scene.instances.empty()) m |= FEATURE_INSTANCES;
    if (!scene.lights.empty()) m |= FEATURE_DELTA_LIGHT;
    if (glm::length(scene.env_radiance) > 0) m |= FEATURE_ENV_LIGHT;
    if (scene.envmap.texture >= 0) m |= FEATURE_ENV_LIGHT | FEATURE_ENVMAP;
    if (scene.camera.thin_lens && scene.camera.aperture_radius > 0) m |= FEATURE_THINLENS;
    return m;
}

std::string describe_features(uint32_t mask) {
    std::string out;
    for (int i = 0; i < FEATURE_COUNT; ++i)
        if (mask & (1u << i)) out += (out.empty() ? "" : " ") + std::string(kFeatureNames[i]);
    return out.empty() ? "(none)" : out;
}

std::vector<std::string> feature_defines(uint32_t mask) {
    std::vector<std::string> d;
    for (int i = 0; i < FEATURE_COUNT; ++i)
        d.push_back(std::string("CS_FEATURE_") + kFeatureNames[i] + "=" + ((mask & (1u << i)) ? "1" : "0"));
    return d;
}

}  // namespace caustic
