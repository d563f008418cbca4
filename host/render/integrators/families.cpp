#include "families.h"

namespace caustic {

const std::vector<AlgorithmFamily>& algorithm_families() {
    static const std::vector<AlgorithmFamily> families = {
        {camera_algorithms, "cl/programs/camera.cl"},           {photon_map_algorithms, "cl/programs/photon_map.cl"},
        {accurate_algorithms, "cl/programs/accurate.cl"},       {progressive_algorithms, "cl/programs/progressive.cl"},
        {pppm_algorithms, "cl/programs/photon_map.cl"},         {ptracer_algorithms, "cl/programs/ptracer.cl"}};
    return families;
}

}  // namespace caustic
