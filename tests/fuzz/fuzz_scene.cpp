// libFuzzer target for the scene loaders: the input is written to a file (XML, OBJ, PLY or Mitsuba
// serialized, chosen at build time by CAUSTIC_FUZZ_OBJ / _PLY / _SERIALIZED) and loaded. Bad input must end in an InputError; anything else
// - a crash, a sanitizer report, another exception, a hang - is a bug. Run with scripts/fuzz.sh.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

#include "scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string dir = [] {
        char tmpl[] = "/tmp/caustic-fuzz-XXXXXX";
        return std::string(mkdtemp(tmpl));
    }();
#if defined(CAUSTIC_FUZZ_OBJ)
    const std::string path = dir + "/input.obj";
#elif defined(CAUSTIC_FUZZ_PLY)
    const std::string path = dir + "/input.ply";
#elif defined(CAUSTIC_FUZZ_SERIALIZED)
    const std::string path = dir + "/input.serialized";
#else
    const std::string path = dir + "/input.xml";
#endif
    {
        std::ofstream out(path, std::ios::binary);
        out.write(reinterpret_cast<const char*>(data), (std::streamsize)size);
    }
    try {
#if defined(CAUSTIC_FUZZ_OBJ)
        caustic::read_obj(path, true);
        caustic::load_scene(path);
#elif defined(CAUSTIC_FUZZ_PLY)
        caustic::read_ply(path);
#elif defined(CAUSTIC_FUZZ_SERIALIZED)
        for (int index : {0, 1}) {
            try {
                caustic::read_serialized(path, index);
            } catch (const caustic::InputError&) {
            }
        }
#else
        caustic::load_scene(path);
#endif
    } catch (const caustic::InputError&) {
        // the expected outcome for bad input
    }
    return 0;
}
