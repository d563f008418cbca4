// image_io.h - linear HDR (.exr through tinyexr, .pfm) and tone-mapped .png (stb), written
// atomically (a temporary file in the same folder, then rename); .exr/.pfm read back for
// references and `caustic compare`.
#pragma once
#include <map>
#include <string>
#include <vector>

namespace caustic {

struct Image {
    int width = 0, height = 0;
    std::vector<float> rgb;  // 3 floats per pixel, top row first
};

// Writes by extension (.exr, .pfm, .png). metadata: EXR string attributes. exposure: PNG only.
void write_image(const std::string& path, const Image& image, const std::map<std::string, std::string>& metadata,
                 double exposure_ev);
Image read_image(const std::string& path);  // .exr or .pfm; throws InputError
bool is_supported_output(const std::string& path);
std::map<std::string, std::string> read_exr_metadata(const std::string& path);
// The PNG's 8-bit sRGB values (exposure 2^ev, clamp, sRGB curve).
unsigned char to_srgb8(float linear);

}  // namespace caustic
