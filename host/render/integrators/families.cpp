#include "families.h"

namespace caustic {

const std::vector<AlgorithmFamily>& algorithm_families() {
    static const std::vector<AlgorithmFamily> families = {camera_algorithms,      photon_map_algorithms, accurate_algorithms,
                                                          progressive_algorithms, pppm_algorithms,       ptracer_algorithms};
    return families;
}

}  // namespace caustic
