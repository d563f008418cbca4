// checkpoint.h - what a render over devices (unit_render.h) has finished, on disk: the merged
// fixed-point film and the numbers of the units in it, so that --resume renders the rest and ends
// with the image of an uninterrupted run, bit for bit on the same kind of device (integer sums
// do not depend on the order of the units).
//
// The file: "caustic checkpoint 2\n", then zlib's compression of the key's lines, the plan, the
// film, the finished units and the states of the chains under way, then the CRC-32 of the compressed bytes. It is keyed by what makes
// the image: the bytes of the scene and of every file it read, --camera and the -D values, the
// algorithm, its parameters, the seed, the sample, pass and photon counts, the film, max_depth,
// the unit size, caustic's version and the devices' kinds; a resume whose key differs is
// refused, naming what differs. The CRC covers everything after the first line.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "fixed_film.h"
#include "integrator.h"

namespace caustic {

struct Scene;

// The key: named parts, each a line of text (a file's part is its content hash).
struct CheckpointKey {
    std::vector<std::pair<std::string, std::string>> parts;
    // "" when equal, else what differs first ("the seed: 3 in the checkpoint, 4 here")
    std::string difference(const CheckpointKey& here) const;
};
// extra: what else changed the scene on its way here (the command line's --camera and -D values)
CheckpointKey checkpoint_key(const Scene& scene, const RenderSettings& settings, const std::vector<std::string>& device_kinds,
                             const std::vector<std::pair<std::string, std::string>>& extra);

struct Checkpoint {
    CheckpointKey key;
    UnitPlan plan;
    FixedFilm film;
    std::vector<uint64_t> units;  // finished, ascending
    // ppm's and sppm's chains under way (a unit each): the chain's number and its state between
    // two passes (Integrator::save_state); the film holds the finished chains alone
    std::vector<std::pair<uint64_t, std::string>> chains;
};

// Written whole beside `path`, then renamed over it (a crash leaves the last checkpoint intact).
void write_checkpoint(const std::string& path, const Checkpoint& checkpoint);
// InputError naming the file: not a checkpoint, corrupt (its CRC), or truncated.
Checkpoint read_checkpoint(const std::string& path);

}  // namespace caustic
