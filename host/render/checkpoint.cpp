#include "checkpoint.h"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <sstream>

#include "caustic_version.h"
#include "common/input_error.h"
#include "common/output_file.h"
#include "kernel_source.h"
#include "scene/scene.h"

namespace caustic {

namespace {

const char kMagic[] = "caustic checkpoint 2\n";

std::string file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "cannot be read for the checkpoint's key");
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// little-endian fields
void put_u64(std::string& out, uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back((char)(v >> (8 * i) & 0xff));
}
void put_string(std::string& out, const std::string& s) {
    put_u64(out, s.size());
    out += s;
}

struct Reader {
    const std::string& data;
    const std::string& path;
    size_t at = 0;
    uint64_t u64() {
        if (data.size() - at < 8) throw InputError(path, 0, "the checkpoint is truncated");
        uint64_t v = 0;
        for (int i = 0; i < 8; ++i) v |= (uint64_t)(unsigned char)data[at + i] << (8 * i);
        at += 8;
        return v;
    }
    std::string string() {
        uint64_t n = u64();
        if (n > data.size() - at) throw InputError(path, 0, "the checkpoint is truncated");
        std::string s = data.substr(at, n);
        at += n;
        return s;
    }
};

}  // namespace

CheckpointKey checkpoint_key(const Scene& scene, const RenderSettings& s, const std::vector<std::string>& device_kinds,
                             const std::vector<std::pair<std::string, std::string>>& extra) {
    CheckpointKey k;
    auto add = [&](const std::string& name, const std::string& value) { k.parts.emplace_back(name, value); };
    for (const std::string& f : scene.files) add("the file " + f, content_hash(file_bytes(f)));
    for (const auto& [name, value] : extra) add(name, value);
    add("the algorithm", s.algo().name);
    std::string params;
    for (const auto& [name, value] : s.params) params += (params.empty() ? "" : " ") + name + "=" + value;
    add("the parameters (and -D)", params);
    add("the seed", std::to_string(s.seed));
    add("the samples per pixel", std::to_string(s.spp));
    add("the passes", std::to_string(s.passes));
    add("the photons", std::to_string(s.photons));
    add("the film", std::to_string(s.width) + "x" + std::to_string(s.height));
    add("max_depth", std::to_string(s.max_depth));
    add("the kernels' features", s.specialise ? "specialised" : "all");
    add("the unit samples", std::to_string(s.unit_samples));  // (the default's inputs: the devices, below)
    std::string defines;
    for (const auto& d : s.kernel_defines) defines += (defines.empty() ? "" : " ") + d;
    add("the kernel defines", defines);
    add("caustic's version", std::string(CAUSTIC_VERSION) + " (" + CAUSTIC_COMMIT + ")");
    std::string kinds;
    for (const auto& d : device_kinds) kinds += (kinds.empty() ? "" : ", ") + d;
    add("the devices", kinds);
    return k;
}

std::string CheckpointKey::difference(const CheckpointKey& here) const {
    for (const auto& [name, value] : parts) {
        auto it = std::find_if(here.parts.begin(), here.parts.end(), [&](const auto& p) { return p.first == name; });
        if (it == here.parts.end()) return name + ": in the checkpoint, not in this render";
        if (it->second != value) return name + ": '" + value + "' in the checkpoint, '" + it->second + "' here";
    }
    for (const auto& [name, value] : here.parts) {
        auto it = std::find_if(parts.begin(), parts.end(), [&](const auto& p) { return p.first == name; });
        if (it == parts.end()) return name + ": in this render, not in the checkpoint";
    }
    return "";
}

void write_checkpoint(const std::string& path, const Checkpoint& c) {
    std::string body;
    put_u64(body, c.key.parts.size());
    for (const auto& [name, value] : c.key.parts) {
        put_string(body, name);
        put_string(body, value);
    }
    put_u64(body, c.plan.units);
    put_u64(body, c.plan.work);
    put_u64(body, c.plan.per_unit);
    put_u64(body, (uint64_t)c.film.mean());
    put_u64(body, (uint64_t)c.film.width());
    put_u64(body, (uint64_t)c.film.height());
    put_u64(body, c.film.samples());
    put_u64(body, c.film.full_pass());
    put_u64(body, c.film.saturated());
    for (uint64_t v : c.film.sums()) put_u64(body, v);
    std::vector<uint32_t> kept = c.film.kept();
    put_u64(body, kept.size());
    for (uint32_t v : kept) put_u64(body, v);
    put_u64(body, c.units.size());
    for (uint64_t u : c.units) put_u64(body, u);
    put_u64(body, c.chains.size());
    for (const auto& [chain, state] : c.chains) {
        put_u64(body, chain);
        put_string(body, state);
    }

    uLongf packed_size = compressBound((uLong)body.size());
    std::string packed(packed_size, '\0');
    if (compress2((Bytef*)packed.data(), &packed_size, (const Bytef*)body.data(), (uLong)body.size(), 1) != Z_OK)
        throw std::runtime_error("cannot write " + path + ": zlib could not compress the checkpoint");
    packed.resize(packed_size);
    std::string out = kMagic, checked;
    put_u64(checked, body.size());
    checked += packed;
    out += checked;
    put_u64(out, crc32_z(0L, (const Bytef*)checked.data(), checked.size()));
    OutputFile file(path);  // beside, then renamed over the last one
    file.write_text(out);
}

Checkpoint read_checkpoint(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "cannot read the checkpoint");
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string data = ss.str();
    const size_t magic = sizeof kMagic - 1;
    if (data.compare(0, magic, kMagic) != 0)
        throw InputError(path, 1, data.compare(0, 19, "caustic checkpoint ") == 0 ? "a checkpoint of another caustic (another format)"
                                                                                 : "not a caustic checkpoint");
    if (data.size() < magic + 16) throw InputError(path, 0, "the checkpoint is truncated");
    Reader tail{data, path, data.size() - 8};
    if (tail.u64() != crc32_z(0L, (const Bytef*)data.data() + magic, data.size() - magic - 8))
        throw InputError(path, 0, "the checkpoint is corrupt or truncated (its CRC-32 does not match)");
    Reader head{data, path, magic};
    uint64_t body_size = head.u64();
    std::string packed = data.substr(magic + 8, data.size() - magic - 16);
    // deflate expands at most about 1032 times: a larger size is not what compress2 wrote
    if (body_size > 1100 * (uint64_t)packed.size() + 4096) throw InputError(path, 0, "the checkpoint is corrupt (its size)");
    std::string body(body_size, '\0');
    uLongf got = (uLongf)body_size;
    if (uncompress((Bytef*)body.data(), &got, (const Bytef*)packed.data(), (uLong)packed.size()) != Z_OK || got != body_size)
        throw InputError(path, 0, "the checkpoint is corrupt (zlib cannot read it)");

    Reader r{body, path};
    Checkpoint c;
    uint64_t parts = r.u64();
    if (parts > 1u << 20) throw InputError(path, 0, "the checkpoint is corrupt (its key)");
    for (uint64_t i = 0; i < parts; ++i) {
        std::string name = r.string();
        c.key.parts.emplace_back(name, r.string());
    }
    c.plan.units = r.u64();
    c.plan.work = r.u64();
    c.plan.per_unit = (uint32_t)r.u64();
    uint64_t mean = r.u64(), w = r.u64(), h = r.u64();
    if (mean > 2 || w == 0 || h == 0 || w * h > (uint64_t)kMaxFilmPixels) throw InputError(path, 0, "the checkpoint is corrupt (its film)");
    c.plan.mean = (FixedFilm::Mean)mean;
    uint64_t samples = r.u64(), full_pass = r.u64(), saturated = r.u64();
    if (w * h * 3 > (body.size() - r.at) / 8) throw InputError(path, 0, "the checkpoint is truncated (its film)");
    std::vector<uint64_t> sums(w * h * 3);
    for (auto& v : sums) v = r.u64();
    uint64_t nkept = r.u64();
    if (nkept != (mean == 0 ? w * h : 0)) throw InputError(path, 0, "the checkpoint is corrupt (its kept samples)");
    std::vector<uint32_t> kept(nkept);
    for (auto& v : kept) v = (uint32_t)r.u64();
    uint64_t nunits = r.u64();
    if (nunits > c.plan.units || nunits > (body.size() - r.at) / 8) throw InputError(path, 0, "the checkpoint is corrupt (its units)");
    c.units.resize(nunits);
    for (size_t i = 0; i < c.units.size(); ++i) {
        c.units[i] = r.u64();
        if (c.units[i] >= c.plan.units || (i > 0 && c.units[i] <= c.units[i - 1]))
            throw InputError(path, 0, "the checkpoint is corrupt (its units' numbers)");
    }
    uint64_t nchains = r.u64();
    if (nchains > c.plan.units || nchains > (body.size() - r.at) / 16) throw InputError(path, 0, "the checkpoint is corrupt (its chains)");
    for (uint64_t i = 0; i < nchains; ++i) {
        uint64_t chain = r.u64();
        if (chain >= c.plan.units || (!c.chains.empty() && chain <= c.chains.back().first))
            throw InputError(path, 0, "the checkpoint is corrupt (its chains' numbers)");
        c.chains.emplace_back(chain, r.string());
    }
        c.film = FixedFilm((int)w, (int)h, c.plan.mean);
    c.film.add_fixed_sums(sums, kept, samples, full_pass ? full_pass : 1, saturated);
    return c;
}

}  // namespace caustic
