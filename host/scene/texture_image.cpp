// texture_image.cpp - the texels of a bitmap texture, read as Mitsuba 3 reads them: 8-bit images
// kept as bytes and (unless raw) decoded from sRGB per texel when looked up, as Mitsuba 3.9 does;
// 16-bit PNGs as floats, decoded at load; float images (EXR, Radiance HDR) linear. Grey images are spread to RGB; alpha is read but no
// texture uses it (Mitsuba drops it too).
#include <stb_image.h>
#include <tinyexr.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <filesystem>

#include "common/input_error.h"
#include "scene.h"
#include "scene_files.h"

namespace caustic {

double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

void read_texture_image(const std::string& path, bool raw, SceneTexture& t) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return (char)std::tolower(c); });
    constexpr int kMaxSide = 1 << 15;
    std::string file;  // from disk, or the bytes an MPI render sent (scene_files.h)
    if (!read_scene_file(path, file)) throw InputError(path, 0, "cannot open the texture image");
    const auto* bytes = reinterpret_cast<const unsigned char*>(file.data());
    if (file.size() > (size_t)INT32_MAX) throw InputError(path, 0, "a texture file of more than 2 GiB");
    const int size = (int)file.size();
    if (ext == ".exr") {
        float* rgba = nullptr;
        const char* err = nullptr;
        int w = 0, h = 0;
        if (LoadEXRFromMemory(&rgba, &w, &h, bytes, file.size(), &err) != TINYEXR_SUCCESS) {
            std::string what = err ? err : "unreadable";
            if (err) FreeEXRErrorMessage(err);
            throw InputError(path, 0, "cannot read the EXR texture: " + what);
        }
        t.width = w;
        t.height = h;
        t.rgba32f.assign(rgba, rgba + (size_t)w * h * 4);
        free(rgba);
    } else if (ext == ".hdr") {
        int w = 0, h = 0, n = 0;
        float* px = stbi_loadf_from_memory(bytes, size, &w, &h, &n, 4);
        if (!px) throw InputError(path, 0, std::string("cannot read the HDR texture: ") + stbi_failure_reason());
        t.width = w;
        t.height = h;
        t.rgba32f.assign(px, px + (size_t)w * h * 4);
        stbi_image_free(px);
    } else if (int w = 0, h = 0, n = 0; stbi_info_from_memory(bytes, size, &w, &h, &n) && (w > kMaxSide || h > kMaxSide)) {
        // refused before its texels are read (a 32768-square 16-bit image would take 8 GiB)
        t.width = w;
        t.height = h;
    } else if (stbi_is_16_bit_from_memory(bytes, size)) {
        // 16-bit PNG: kept at 16 bits as Mitsuba keeps it, as linear floats (decoded from sRGB
        // here unless raw: Mitsuba decodes wider-than-8-bit images when it loads them)
        int w = 0, h = 0, n = 0;
        stbi_us* px = stbi_load_16_from_memory(bytes, size, &w, &h, &n, 4);
        if (!px) throw InputError(path, 0, std::string("cannot read the texture image: ") + stbi_failure_reason());
        t.width = w;
        t.height = h;
        if (w > 0 && h > 0 && (size_t)w * h <= (size_t(1) << 28)) {
            t.rgba32f.resize((size_t)w * h * 4);
            for (size_t i = 0; i < t.rgba32f.size(); ++i) {
                double c = px[i] / 65535.0;
                if (!raw && i % 4 != 3) c = srgb_to_linear(c);
                t.rgba32f[i] = (float)c;
            }
        }
        stbi_image_free(px);
    } else {
        int w = 0, h = 0, n = 0;
        unsigned char* px = stbi_load_from_memory(bytes, size, &w, &h, &n, 4);  // grey spread to RGB, alpha 255 when absent
        if (!px) throw InputError(path, 0, std::string("cannot read the texture image: ") + stbi_failure_reason());
        t.width = w;
        t.height = h;
        t.rgba8.assign(px, px + (size_t)w * h * 4);
        stbi_image_free(px);
        t.srgb = !raw;
    }
    if (t.width <= 0 || t.height <= 0 || t.width > kMaxSide || t.height > kMaxSide)
        throw InputError(path, 0, "a texture of " + std::to_string(t.width) + " x " + std::to_string(t.height) +
                                      " texels (1 to 32768 a side)");
    if ((!t.rgba32f.empty() || t.rgba8.empty()) && (size_t)t.width * t.height > (size_t(1) << 28))
        throw InputError(path, 0, "a float texture of more than 2^28 texels (16384 x 16384)");
    for (size_t i = 0; i < t.rgba32f.size(); ++i)
        if (!std::isfinite(t.rgba32f[i]) || (t.rgba32f[i] < 0 && i % 4 != 3))
            throw InputError(path, 0, "texel " + std::to_string(i / 4) + " holds " + std::to_string(t.rgba32f[i]) +
                                          ": a texel must be finite and not negative");
}

}  // namespace caustic
