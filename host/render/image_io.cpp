#include "image_io.h"

#include "common/output_file.h"

#include <cerrno>

#include <tinyexr.h>
#include <stb_image_write.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "common/input_error.h"

namespace caustic {
namespace fs = std::filesystem;

static std::string extension(const std::string& path) {
    std::string e = fs::path(path).extension().string();
    for (auto& c : e) c = (char)tolower(c);
    return e;
}

bool is_supported_output(const std::string& path) {
    std::string e = extension(path);
    return e == ".exr" || e == ".pfm" || e == ".png";
}

unsigned char to_srgb8(float v) {
    if (!(v > 0.0f)) return 0;
    if (v >= 1.0f) return 255;
    float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
    return (unsigned char)std::lround(s * 255.0f);
}

static void write_exr(const std::string& path, const Image& img, const std::map<std::string, std::string>& meta) {
    EXRHeader header;
    InitEXRHeader(&header);
    EXRImage image;
    InitEXRImage(&image);
    size_t n = (size_t)img.width * img.height;
    std::vector<float> ch[3];
    for (int c = 0; c < 3; ++c) {
        ch[c].resize(n);
        for (size_t i = 0; i < n; ++i) ch[c][i] = img.rgb[3 * i + c];
    }
    float* ptrs[3] = {ch[2].data(), ch[1].data(), ch[0].data()};  // B, G, R: channels sorted by name
    image.images = reinterpret_cast<unsigned char**>(ptrs);
    image.num_channels = 3;
    image.width = img.width;
    image.height = img.height;
    header.num_channels = 3;
    std::vector<EXRChannelInfo> channels(3);
    std::strcpy(channels[0].name, "B");
    std::strcpy(channels[1].name, "G");
    std::strcpy(channels[2].name, "R");
    header.channels = channels.data();
    int pixel_types[3] = {TINYEXR_PIXELTYPE_FLOAT, TINYEXR_PIXELTYPE_FLOAT, TINYEXR_PIXELTYPE_FLOAT};
    header.pixel_types = pixel_types;
    header.requested_pixel_types = pixel_types;
    header.compression_type = TINYEXR_COMPRESSIONTYPE_ZIP;
    std::vector<EXRAttribute> attrs(meta.size());
    std::vector<std::string> values;
    values.reserve(meta.size());
    size_t k = 0;
    for (const auto& kv : meta) {
        std::memset(&attrs[k], 0, sizeof(EXRAttribute));
        std::snprintf(attrs[k].name, sizeof attrs[k].name, "%s", kv.first.c_str());
        std::snprintf(attrs[k].type, sizeof attrs[k].type, "string");
        values.push_back(kv.second);
        attrs[k].value = reinterpret_cast<unsigned char*>(const_cast<char*>(values.back().c_str()));
        attrs[k].size = (int)values.back().size();
        ++k;
    }
    header.num_custom_attributes = (int)attrs.size();
    header.custom_attributes = attrs.empty() ? nullptr : attrs.data();
    const char* err = nullptr;
    int ret = SaveEXRImageToFile(&image, &header, path.c_str(), &err);
    header.channels = nullptr;  // not owned by tinyexr
    header.pixel_types = nullptr;
    header.requested_pixel_types = nullptr;
    header.custom_attributes = nullptr;
    header.num_custom_attributes = 0;
    if (ret != TINYEXR_SUCCESS) {
        std::string msg = err ? err : "unknown error";
        if (err) FreeEXRErrorMessage(err);
        throw std::runtime_error("cannot write " + path + ": " + msg);
    }
}

static void write_pfm(const std::string& path, const Image& img) {
    std::ofstream out(path, std::ios::binary);
    if (!out) throw std::runtime_error("cannot write " + path);
    out << "PF\n" << img.width << " " << img.height << "\n-1.0\n";
    for (int y = img.height - 1; y >= 0; --y)  // PFM stores the bottom row first
        out.write(reinterpret_cast<const char*>(&img.rgb[(size_t)y * img.width * 3]), (std::streamsize)img.width * 3 * 4);
    if (!out) throw std::runtime_error("cannot write " + path);
}

static void write_png(const std::string& path, const Image& img, double ev) {
    float scale = (float)std::pow(2.0, ev);
    std::vector<unsigned char> px(img.rgb.size());
    for (size_t i = 0; i < px.size(); ++i) px[i] = to_srgb8(img.rgb[i] * scale);
    if (!stbi_write_png(path.c_str(), img.width, img.height, 3, px.data(), img.width * 3))
        throw std::runtime_error("cannot write " + path);
}

void write_image(OutputFile& out, const Image& img, const std::map<std::string, std::string>& meta, double ev, bool again) {
    std::string ext = extension(out.path());
    const std::string& tmp = out.temp_path();
    if (ext == ".exr") write_exr(tmp, img, meta);
    else if (ext == ".pfm") write_pfm(tmp, img);
    else if (ext == ".png") write_png(tmp, img, ev);
    else throw std::runtime_error("unknown image format '" + ext + "' (use .exr, .pfm or .png)");
    out.commit(again);
}

void write_image(const std::string& path, const Image& img, const std::map<std::string, std::string>& meta, double ev) {
    OutputFile out(path);  // the reason a file cannot be made, in the OS's words, before any encoder runs
    write_image(out, img, meta, ev, false);
}

static Image read_pfm(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "cannot open the image");
    std::string magic;
    int w = 0, h = 0;
    double scale = 0;
    in >> magic >> w >> h >> scale;
    in.get();
    if (!in || (magic != "PF" && magic != "Pf")) throw InputError(path, 1, "not a PFM file");
    if (w <= 0 || h <= 0 || (long long)w * h > (1ll << 28)) throw InputError(path, 1, "bad PFM size");
    int channels = magic == "PF" ? 3 : 1;
    std::vector<float> raw((size_t)w * h * channels);
    in.read(reinterpret_cast<char*>(raw.data()), (std::streamsize)raw.size() * 4);
    if (!in) throw InputError(path, 0, "the PFM file is truncated");
    bool big_endian = scale > 0;
    if (big_endian)
        for (auto& f : raw) { uint32_t u; std::memcpy(&u, &f, 4); u = __builtin_bswap32(u); std::memcpy(&f, &u, 4); }
    Image img{w, h, std::vector<float>((size_t)w * h * 3)};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c)
                img.rgb[((size_t)y * w + x) * 3 + c] = raw[((size_t)(h - 1 - y) * w + x) * channels + (channels == 3 ? c : 0)];
    return img;
}

Image read_image(const std::string& path) {
    std::string ext = extension(path);
    if (!fs::exists(path)) throw InputError(path, 0, "no such image");
    if (ext == ".pfm") return read_pfm(path);
    if (ext != ".exr") throw InputError(path, 0, "unsupported image format '" + ext + "' (.exr or .pfm)");
    float* rgba = nullptr;
    int w = 0, h = 0;
    const char* err = nullptr;
    if (LoadEXR(&rgba, &w, &h, path.c_str(), &err) != TINYEXR_SUCCESS) {
        std::string msg = err ? err : "unknown error";
        if (err) FreeEXRErrorMessage(err);
        throw InputError(path, 0, "cannot read the EXR image: " + msg);
    }
    Image img{w, h, std::vector<float>((size_t)w * h * 3)};
    for (size_t i = 0; i < (size_t)w * h; ++i)
        for (int c = 0; c < 3; ++c) img.rgb[3 * i + c] = rgba[4 * i + c];
    free(rgba);
    return img;
}

std::map<std::string, std::string> read_exr_metadata(const std::string& path) {
    std::map<std::string, std::string> out;
    EXRVersion version;
    if (ParseEXRVersionFromFile(&version, path.c_str()) != TINYEXR_SUCCESS) return out;
    EXRHeader header;
    InitEXRHeader(&header);
    const char* err = nullptr;
    if (ParseEXRHeaderFromFile(&header, &version, path.c_str(), &err) != TINYEXR_SUCCESS) {
        if (err) FreeEXRErrorMessage(err);
        return out;
    }
    for (int i = 0; i < header.num_custom_attributes; ++i) {
        const EXRAttribute& a = header.custom_attributes[i];
        if (std::string(a.type) == "string")
            out[a.name] = std::string(reinterpret_cast<const char*>(a.value), (size_t)a.size);
    }
    FreeEXRHeader(&header);
    return out;
}

}  // namespace caustic
