// spectrum.cpp - measured spectra as Mitsuba 3's RGB variants see them (spectrum.h). The
// integration is Mitsuba's, step for step, so that the triples agree to float rounding: 1000
// evenly spaced wavelengths over the CIE tables' 360-830 nm, those outside the spectrum's samples
// skipped, the spectrum linear between its samples, the tables linear between theirs.
#include "spectrum.h"
#include "scene_files.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "common/input_error.h"

namespace caustic {
namespace {

struct CieSample { float wavelength, x, y, z, d65; };
const CieSample kCie[] = {
#include "cie_tables.inc"
};
constexpr int kCieSamples = (int)(sizeof kCie / sizeof kCie[0]);
constexpr double kCieMin = 360.0, kCieMax = 830.0;
constexpr double kYNormalisation = 1.0 / 106.7502593994140625;  // a unit spectrum: luminance 1

// The tables at wavelength w (within [360, 830]), linear between samples.
CieSample cie_at(double w) {
    double t = (w - kCieMin) * ((kCieSamples - 1) / (kCieMax - kCieMin));
    int i0 = std::min(std::max((int)t, 0), kCieSamples - 2);
    double b = t - i0, a = 1.0 - b;
    const CieSample &p = kCie[i0], &q = kCie[i0 + 1];
    return {(float)w, (float)(a * p.x + b * q.x), (float)(a * p.y + b * q.y), (float)(a * p.z + b * q.z),
            (float)(a * p.d65 + b * q.d65)};
}

// Linear sRGB (ITU-R BT.709 primaries, D65 white) from CIE XYZ.
glm::dvec3 xyz_to_srgb(glm::dvec3 c) {
    return {3.240479 * c.x - 1.537150 * c.y - 0.498535 * c.z, -0.969256 * c.x + 1.875991 * c.y + 0.041556 * c.z,
            0.055648 * c.x - 0.204043 * c.y + 1.057311 * c.z};
}

bool parse_double(const std::string& s, double& v) {
    const char* b = s.c_str();
    char* e = nullptr;
    errno = 0;
    v = std::strtod(b, &e);
    if (e == b || errno == ERANGE) return false;
    while (*e == ' ' || *e == '\t' || *e == '\r') ++e;
    return *e == '\0';
}

std::string trim(const std::string& s) {
    size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
    return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

}  // namespace

glm::dvec3 spectrum_to_rgb(const SampledSpectrum& s, SpectrumRole role, bool* clamped) {
    const bool d65 = role != SpectrumRole::Emission;
    const int steps = 1000;
    glm::dvec3 xyz(0.0);
    size_t k = 0;  // the spectrum's interval [k, k + 1] holding w (w only grows)
    for (int i = 0; i < steps; ++i) {
        double w = kCieMin + (i / (double)(steps - 1)) * (kCieMax - kCieMin);
        if (w < s.wavelengths.front() || w > s.wavelengths.back()) continue;
        while (k + 2 < s.wavelengths.size() && s.wavelengths[k + 1] <= w) ++k;
        double w0 = s.wavelengths[k], w1 = s.wavelengths[k + 1], v0 = s.values[k], v1 = s.values[k + 1];
        double v = ((w - w1) * v0 + (w0 - w) * v1) / (w0 - w1);
        CieSample c = cie_at(w);
        xyz += glm::dvec3(c.x, c.y, c.z) * (v * (d65 ? (double)c.d65 : 1.0));
    }
    xyz *= (kCieMax - kCieMin) * kYNormalisation / steps;
    glm::dvec3 rgb = xyz_to_srgb(xyz), out = glm::max(rgb, glm::dvec3(0.0));
    if (role == SpectrumRole::Reflectance) out = glm::min(out, glm::dvec3(1.0));
    if (clamped) *clamped = out != rgb;
    return out;
}

glm::dvec3 uniform_spectrum_rgb(double value, SpectrumRole role) {
    if (role != SpectrumRole::Emission) return glm::dvec3(value);
    return value * xyz_to_srgb(glm::dvec3(1.0));
}

std::string spectrum_problem(const SampledSpectrum& s) {
    if (s.wavelengths.size() != s.values.size()) return "every wavelength needs a value";
    if (s.wavelengths.size() < 2) return "a measured spectrum needs at least two wavelengths";
    for (size_t i = 0; i < s.wavelengths.size(); ++i) {
        if (!std::isfinite(s.wavelengths[i]) || !std::isfinite(s.values[i]))
            return "wavelengths and values must be finite";
        if (!(s.wavelengths[i] > 0.0)) return "wavelengths must be positive (nm)";
        if (i > 0 && !(s.wavelengths[i] > s.wavelengths[i - 1]))
            return "wavelengths must increase (" + std::to_string(s.wavelengths[i]) + " after " + std::to_string(s.wavelengths[i - 1]) + ")";
    }
    return "";
}

std::string parse_spectrum_pairs(const std::string& text, SampledSpectrum& out) {
    out = {};
    // pairs apart by commas or white space, or both (Mitsuba's tokens)
    std::string spaced = text;
    for (char& c : spaced)
        if (c == ',') c = ' ';
    std::istringstream ss(spaced);
    for (std::string item; ss >> item;) {
        size_t colon = item.find(':');
        double w, v;
        if (colon == std::string::npos || !parse_double(trim(item.substr(0, colon)), w) || !parse_double(trim(item.substr(colon + 1)), v))
            return "'" + item + "' is not a wavelength:value pair";
        out.wavelengths.push_back(w);
        out.values.push_back(v);
    }
    return spectrum_problem(out);
}

SampledSpectrum read_spd_file(const std::string& path) {
    std::string text;
    if (!read_scene_file(path, text)) throw InputError(path, 0, "cannot open the spectrum file");
    std::istringstream in(text);
    SampledSpectrum s;
    std::string line;
    int number = 0, last = 0;
    while (std::getline(in, line)) {
        ++number;
        line = line.substr(0, line.find('#'));
        std::istringstream ls(line);
        std::vector<std::string> fields;
        for (std::string t; ls >> t;) fields.push_back(t);
        if (fields.empty()) continue;
        double w, v;
        if (fields.size() != 2) throw InputError(path, number, "a line needs a wavelength and a value (found " + std::to_string(fields.size()) + " fields)");
        if (!parse_double(fields[0], w) || !parse_double(fields[1], v))
            throw InputError(path, number, "'" + trim(line) + "' is not a wavelength and a value");
        // each line's own problems at its line (a lone first sample passes spectrum_problem's count)
        if (!std::isfinite(w) || !std::isfinite(v)) throw InputError(path, number, "wavelengths and values must be finite");
        if (!(w > 0.0)) throw InputError(path, number, "wavelengths must be positive (nm)");
        s.wavelengths.push_back(w);
        s.values.push_back(v);
        std::string problem = spectrum_problem(s);
        if (!problem.empty() && s.wavelengths.size() >= 2) throw InputError(path, number, problem);
        last = number;
    }
    std::string problem = spectrum_problem(s);
    if (!problem.empty()) throw InputError(path, last, problem);
    return s;
}

}  // namespace caustic
