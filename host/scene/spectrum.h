// spectrum.h - measured spectra in scene files: `<spectrum value="400:0.2, 500:0.4"/>` (pairs of
// wavelength in nm and value) and `<spectrum filename="x.spd"/>` (Mitsuba's text format: a pair a
// line, `#` to the end of a line a comment). caustic renders in RGB, so each spectrum becomes the
// one RGB triple Mitsuba 3's RGB variants make of it: integrated against the CIE 1931 matching
// functions (weighted by the D65 illuminant for what is not an emitter), converted to linear sRGB.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace caustic {

// Wavelengths (nm, strictly increasing) and the value at each: linear between them, nothing
// outside them.
struct SampledSpectrum {
    std::vector<double> wavelengths, values;
};

// What a spectrum is in the scene, which decides how Mitsuba turns it into RGB.
enum class SpectrumRole {
    Reflectance,  // a bounded texture (reflectances): D65-weighted, the triple clamped into [0, 1]
    Unbounded,    // eta, k: D65-weighted, negative channels clamped to 0
    Emission,     // radiance, intensity, irradiance: no illuminant, negative channels clamped to 0
};

// The RGB triple of a sampled spectrum in `role`; `clamped` (if given) says whether a channel was
// clamped (an out-of-gamut colour: Mitsuba warns).
glm::dvec3 spectrum_to_rgb(const SampledSpectrum& s, SpectrumRole role, bool* clamped = nullptr);
// A spectrum of one value everywhere: grey, except for an emitter, where Mitsuba's RGB variants
// give what a flat spectrum looks like under sRGB's D65 white (value x (1.205, 0.948, 0.909)).
glm::dvec3 uniform_spectrum_rgb(double value, SpectrumRole role);

// `<spectrum value=...>`'s pairs "w:v, w:v, ..."; an empty string on success, else what is wrong.
std::string parse_spectrum_pairs(const std::string& text, SampledSpectrum& out);
// A .spd file; throws InputError naming the file and the line.
SampledSpectrum read_spd_file(const std::string& path);
// What is wrong with a spectrum's samples (at least two, finite, wavelengths strictly increasing), or "".
std::string spectrum_problem(const SampledSpectrum& s);

}  // namespace caustic
