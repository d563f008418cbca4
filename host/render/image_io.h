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

class OutputFile;

// Writes by extension (.exr, .pfm, .png) into a claimed output (common/output_file.h) and commits
// it (with `again`, claimed anew for a later version). metadata: EXR string attributes. exposure:
// PNG only. Throws std::runtime_error naming the file.
void write_image(OutputFile& out, const Image& image, const std::map<std::string, std::string>& metadata, double exposure_ev,
                 bool again = false);
// Claims path, writes and commits it.
void write_image(const std::string& path, const Image& image, const std::map<std::string, std::string>& metadata,
                 double exposure_ev);
Image read_image(const std::string& path);  // .exr or .pfm; throws InputError
bool is_supported_output(const std::string& path);
std::map<std::string, std::string> read_exr_metadata(const std::string& path);
// The PNG's 8-bit sRGB values (exposure 2^ev, clamp, sRGB curve).
unsigned char to_srgb8(float linear);

}  // namespace caustic
