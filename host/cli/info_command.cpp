// info_command.cpp - `caustic devices` and `caustic info`.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>

#include "backend.h"
#include "commands.h"
#include "render/algorithms.h"
#include "scene/gpu_scene.h"

namespace caustic {

int run_devices() {
    std::vector<std::string> notes;
    auto list = list_devices(&notes);
    printf("%-5s %-7s %-34s %-44s %-4s %5s %10s  %-9s %s\n", "index", "backend", "platform", "device", "type", "units", "memory", "name",
           "pci");
    for (const auto& d : list)
        printf("%-5d %-7s %-34.34s %-44.44s %-4s %5d %7.1f GiB  %-9s %s\n", d.index, backend_name(d.backend), d.platform.c_str(),
               d.name.c_str(), d.is_gpu ? "GPU" : "CPU", d.compute_units, d.memory_bytes / 1073741824.0, device_name(d).c_str(),
               d.pci.empty() ? "-" : d.pci.c_str());
    // one card under two backends (CUDA and NVIDIA's OpenCL): the same PCI location
    for (size_t i = 0; i < list.size(); ++i)
        for (size_t j = 0; j < i; ++j)
            if (!list[i].pci.empty() && list[i].pci == list[j].pci) {
                printf("note: %s is the card of %s (PCI %s)\n", device_name(list[i]).c_str(), device_name(list[j]).c_str(), list[i].pci.c_str());
                break;
            }
    for (const auto& n : notes) printf("note: %s\n", n.c_str());
    if (list.empty()) printf("no device found: install pocl-opencl-icd for the CPU (scripts/install-deps.sh)\n");
    return 0;
}

int run_info(const std::string& path, const std::vector<std::string>& define_args, const std::string& algo_name) {
    Scene scene = load_scene_with_defines(path, define_args);  // the parameters as a render takes them
    const AlgorithmInfo& algo = algorithm_or_default(algo_name.empty() ? scene.integrator : algo_name);
    const auto& params = scene.integrator_params;
    for (const auto& w : check_params(algo, params, scene.integrator_param_lines)) scene.warnings.push_back(w);
    for (const auto& w : scene.warnings) std::cerr << w << "\n";
    GpuScene g = build_gpu_scene(scene, scene.width, scene.height, 8);
    size_t meshes = 0, spheres = 0, disks = 0;
    for (const auto& s : scene.shapes) {
        if (s.kind == SceneShape::Mesh) ++meshes;
        else if (s.kind == SceneShape::Sphere) ++spheres;
        else ++disks;
    }
    glm::dvec3 lo, hi;
    scene.bounds(lo, hi);
    // SceneMaterial::Type's order
    const char* mat_names[] = {"diffuse",        "conductor",       "dielectric", "thindielectric", "mixture",
                               "roughconductor", "roughdielectric", "plastic",    "roughplastic",   "principled"};
    const int mat_types = (int)(sizeof(mat_names) / sizeof(mat_names[0]));
    static_assert(sizeof(mat_names) / sizeof(mat_names[0]) == SceneMaterial::Principled + 1, "a name for every material type");
    printf("scene       %s\n", path.c_str());
    printf("film        %d x %d, %d spp, integrator %s\n", scene.width, scene.height, scene.spp, (scene.integrator.empty() ? default_algorithm().name + " (the default)" : scene.integrator).c_str());
    printf("shapes      %zu (%zu meshes, %zu spheres, %zu disks)\n", scene.shapes.size(), meshes, spheres, disks);
    printf("triangles   %zu\n", scene.triangle_count());
    if (!scene.groups.empty()) {
        size_t members = 0;
        for (const auto& gr : scene.groups) members += gr.shapes.size();
        printf("instances   %zu of %zu shapegroups (%zu of the shapes above, stored once)\n", scene.instances.size(), scene.groups.size(),
               members);
    }
    printf("lights      %d area (emitting primitives), %zu point/spot/directional%s\n", g.info.num_area_lights,
           scene.lights.size(), glm::length(scene.env_radiance) > 0 ? ", constant environment" : "");
    if (scene.envmap.texture >= 0) {
        const SceneTexture& t = scene.textures[scene.envmap.texture];
        printf("envmap      %d x %d texels, scale %g, mean radiance %.4g (%s); %d x %d sampling cells\n", t.width, t.height,
               (double)scene.envmap.scale, (double)(g.info.env_radiance.x + g.info.env_radiance.y + g.info.env_radiance.z) / 3.0,
               scene.envmap.origin.c_str(), t.width, t.height - 1);
    }
    int textured = 0;
    size_t cells = 0, floats = 0;
    for (int i = 0; i < g.info.num_area_lights; ++i) {
        const Light& l = g.lights[i];
        int shape;
        std::memcpy(&shape, &g.prims[l.prim].a.w, sizeof shape);
        if (g.shapes[shape].radiance_texture < 0) continue;
        ++textured;
        if (l.grid_offset >= 0) {
            cells += (size_t)l.grid_n * l.grid_n;
            floats += (size_t)l.grid_n * l.grid_n + l.grid_n;  // the cells' and the rows' cdfs
        }
    }
    if (textured)
        printf("            %d of them textured: their points drawn by %zu grid cells (%.1f MiB)\n", textured, cells,
               floats * sizeof(float) / 1048576.0);
    printf("materials   ");
    int counts[mat_types] = {0}, metals = 0;
    for (const auto& m : scene.materials) {
        counts[m.type]++;
        metals += m.complex_ior;
    }
    bool first = true;
    for (int i = 0; i < mat_types; ++i)
        if (counts[i]) { printf("%s%d %s", first ? "" : ", ", counts[i], mat_names[i]); first = false; }
    if (metals) printf(" (%d of the conductors with a complex index of refraction)", metals);
    printf("\n");
    printf("bounds      (%g, %g, %g) - (%g, %g, %g)\n", lo.x, lo.y, lo.z, hi.x, hi.y, hi.z);
    printf("bvh         %zu nodes, built in %.3f s\n", g.nodes.size(), g.bvh_build_seconds);
    // the scene's arrays on a device, largest first, and per triangle where there are many
    auto arrays = scene_device_bytes(g);
    size_t device_total = 0;
    for (const auto& a : arrays) device_total += a.bytes;
    std::stable_sort(arrays.begin(), arrays.end(), [](const auto& a, const auto& b) { return a.bytes > b.bytes; });
    printf("device      %.1f MiB", device_total / 1048576.0);
    if (scene.triangle_count() > 0) printf(", %.1f bytes per triangle", (double)device_total / scene.triangle_count());
    printf(" (");
    for (size_t i = 0; i < arrays.size() && i < 4; ++i)
        printf("%s%s %.1f MiB", i ? ", " : "", arrays[i].name, arrays[i].bytes / 1048576.0);
    printf("%s)\n", arrays.size() > 4 ? ", ..." : "");
    printf("features    %s\n", describe_features(g.features).c_str());
    bool specular = g.features & FEATURE_SPECULAR_ANY;
    printf("skipped     ");
    std::vector<std::string> skip;
    if (!specular) skip.push_back("caustic photon map and caustic photon pass (no specular surface)");
    if (!specular) skip.push_back("specular chains of eye rays");
    if (!(g.features & FEATURE_DIELECTRIC)) skip.push_back("refraction code (no dielectric)");
    if (!(g.features & FEATURE_ANALYTIC)) skip.push_back("sphere/disk intersection (triangles only)");
    if (!(g.features & FEATURE_AREA_LIGHT)) skip.push_back("area-light sampling");
    if (!(g.features & FEATURE_DELTA_LIGHT)) skip.push_back("point/spot/directional lights");
    if (!(g.features & FEATURE_ENV_LIGHT)) skip.push_back("environment lighting");
    else if (!(g.features & FEATURE_ENVMAP)) skip.push_back("environment-map lookup and sampling (a constant environment)");
    if (!(g.features & FEATURE_THINLENS)) skip.push_back("thin-lens sampling");
    if (skip.empty()) printf("nothing: the scene uses every feature\n");
    for (size_t i = 0; i < skip.size(); ++i) printf("%s%s\n", i ? "            " : "", skip[i].c_str());
    // the registry's algorithms, as --algo takes them
    printf("algorithms  ");
    bool first_algo = true;
    for (const auto& a : algorithms()) {
        std::string depth = a.default_max_depth < 0 ? "unlimited" : std::to_string(a.default_max_depth);
        printf("%s%-12s %s (max_depth %s)\n", first_algo ? "" : "            ", a.name.c_str(), a.summary.c_str(), depth.c_str());
        first_algo = false;
    }
    printf("parameters  of %s (-D name=value; * set by the scene or -D)\n", algo.name.c_str());
    for (const ParamSpec* p : params_of(algo)) {
        auto it = params.find(p->name);
        std::string value = it != params.end() && !it->second.empty() ? it->second + "*" : p->def;
        if (p->name == "max_depth" && value.empty()) value = std::to_string(algo.default_max_depth);
        printf("            %-24s %-10s %s; %s\n", p->name.c_str(), value.c_str(), p->values().c_str(), p->doc.c_str());
    }
    return 0;
}

}  // namespace caustic
