// Measured spectra in scene files (host/scene/spectrum.h): each becomes the RGB triple Mitsuba 3's
// RGB variants make of it, in each role (reflectance, eta and k, emission); flat spectra give the
// whites they must; bad spectra are refused with the file and the line.
#include <catch2/catch.hpp>

#include <fstream>
#include <map>
#include <sstream>

#include "scene/scene.h"
#include "scene/spectrum.h"
#include "test_support.h"

using namespace caustic;

namespace {

const char* kHead = R"(<scene version="3.0.0">
<sensor type="perspective"><transform name="to_world"><lookat origin="0,0,5" target="0,0,0"/></transform></sensor>
)";

std::string spectra_dir() { return test_source_dir() + "/tests/data/spectra/"; }

// scripts/spectrum-refs.py's triples, by case name
std::map<std::string, glm::dvec3> mitsuba_triples() {
    std::ifstream in(spectra_dir() + "mitsuba.txt");
    std::map<std::string, glm::dvec3> out;
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        std::istringstream ls(line);
        std::string name;
        glm::dvec3 v;
        ls >> name >> v.x >> v.y >> v.z;
        out[name] = v;
    }
    return out;
}

// The <spectrum> element of a case: its attributes with any filename made absolute (the scene
// is written elsewhere)
std::string spectrum_element(const std::string& param, const std::string& attrs) {
    std::string a = attrs;
    size_t at = a.find("filename=\"");
    if (at != std::string::npos) a.insert(at + 10, spectra_dir());
    return "<spectrum name=\"" + param + "\" " + a + "/>";
}

}  // namespace

TEST_CASE("a measured spectrum becomes the RGB triple Mitsuba 3 makes of it, as a reflectance, eta and k, and emission", "[scene]") {
    auto ref = mitsuba_triples();
    REQUIRE(ref.size() == 10);
    // the cases of scripts/spectrum-refs.py: name, where the spectrum goes, its attributes
    struct Case { const char* name; const char* where; const char* param; const char* attrs; };
    const Case cases[] = {
        {"diffuse-pairs", "diffuse", "reflectance", "value=\"400:0.2, 500:0.5, 700:0.9\""},
        {"diffuse-pairs", "diffuse", "reflectance", "value=\"400:0.2 500:0.5,700:0.9\""},  // white space or commas, as in Mitsuba
        {"diffuse-file", "diffuse", "reflectance", "filename=\"smooth.spd\""},
        {"diffuse-spike", "diffuse", "reflectance", "value=\"500:0, 520:1, 540:0\""},
        {"conductor-eta-file", "conductor", "eta", "filename=\"partial.spd\""},
        {"conductor-k-pairs", "conductor", "k", "value=\"380:3.5, 550:2.5, 780:1.5\""},
        {"area-pairs", "area", "radiance", "value=\"400:1, 500:2, 700:3\""},
        {"area-file", "area", "radiance", "filename=\"smooth.spd\""},
        {"area-uniform", "area", "radiance", "value=\"2\""},
        {"point-uniform", "point", "intensity", "value=\"5\""},
        {"constant-pairs", "constant", "radiance", "value=\"360:0.5, 830:1.5\""},
    };
    for (const Case& c : cases) {
        std::string where = c.where, el = spectrum_element(c.param, c.attrs), body;
        if (where == "diffuse" || where == "conductor")
            body = "<shape type=\"sphere\"><bsdf type=\"" + where + "\">" + el + "</bsdf></shape>\n";
        else if (where == "area")
            body = "<shape type=\"sphere\"><emitter type=\"area\">" + el + "</emitter></shape>\n";
        else
            body = "<shape type=\"sphere\"/><emitter type=\"" + where + "\">" + el + "</emitter>\n";
        Scene s = load_scene(write_temp_file(std::string("spectrum-") + c.name + ".xml", std::string(kHead) + body + "</scene>\n"));
        glm::dvec3 got;
        if (where == "diffuse") got = s.materials[s.shapes[0].material].diffuse;
        else if (where == "conductor") got = std::string(c.param) == "eta" ? s.materials[s.shapes[0].material].eta : s.materials[s.shapes[0].material].k;
        else if (where == "area") got = s.shapes[0].radiance;
        else if (where == "point") got = s.lights.at(0).intensity;
        else got = s.env_radiance;
        glm::dvec3 want = ref.at(c.name);
        INFO(c.name << ": caustic (" << got.x << ", " << got.y << ", " << got.z << "), Mitsuba (" << want.x << ", " << want.y << ", " << want.z << ")");
        for (int i = 0; i < 3; ++i) CHECK(got[i] == Approx(want[i]).epsilon(1e-5).margin(1e-7));
        // the spike lies outside sRGB: clamped, with Mitsuba's warning
        if (std::string(c.name) == "diffuse-spike") {
            bool warned = false;
            for (const auto& w : s.warnings) warned |= w.find("outside sRGB and was clamped") != std::string::npos;
            CHECK(warned);
        }
    }
}

TEST_CASE("flat spectra: a unit reflectance is white under D65, a flat emitter's pairs equal its single value", "[scene]") {
    SampledSpectrum flat{{360.0, 830.0}, {1.0, 1.0}};
    // D65 is sRGB's white: a reflectance of 1 everywhere is (1, 1, 1) up to the tables' rounding
    glm::dvec3 white = spectrum_to_rgb(flat, SpectrumRole::Reflectance);
    INFO("reflectance 1: " << white.x << ", " << white.y << ", " << white.z);
    for (int i = 0; i < 3; ++i) CHECK(white[i] == Approx(1.0).epsilon(0.01));
    // an emitter's flat spectrum, given as pairs or as one number: the same equal-energy white
    glm::dvec3 pairs = spectrum_to_rgb(flat, SpectrumRole::Emission), one = uniform_spectrum_rgb(1.0, SpectrumRole::Emission);
    INFO("emission 1: pairs " << pairs.x << ", " << pairs.y << ", " << pairs.z << "; one number " << one.x << ", " << one.y << ", " << one.z);
    for (int i = 0; i < 3; ++i) CHECK(pairs[i] == Approx(one[i]).epsilon(0.01));
    CHECK(uniform_spectrum_rgb(0.3, SpectrumRole::Reflectance) == glm::dvec3(0.3));
    // linear in the values: twice the spectrum, twice the triple
    SampledSpectrum s{{400.0, 550.0, 700.0}, {0.1, 0.7, 0.3}}, s2{{400.0, 550.0, 700.0}, {0.2, 1.4, 0.6}};
    glm::dvec3 a = spectrum_to_rgb(s, SpectrumRole::Unbounded), b = spectrum_to_rgb(s2, SpectrumRole::Unbounded);
    for (int i = 0; i < 3; ++i) CHECK(b[i] == Approx(2.0 * a[i]).epsilon(1e-12));
}

TEST_CASE("bad spectra name the file and the line", "[scene][badinput]") {
    auto error = [](const std::string& name, const std::string& text) -> std::string {
        try {
            load_scene(write_temp_file("bad/" + name, text));
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    };
    auto bsdf = [](const std::string& type, const std::string& el) {
        return std::string(kHead) + "<bsdf type=\"" + type + "\" id=\"a\">\n" + el + "\n</bsdf>\n</scene>\n";
    };
    struct Case { const char* name; std::string text; const char* needle; const char* where; };
    std::string spd3 = write_temp_file("bad/three.spd", "# ok\n400 1.0\n500 1.0 7\n");
    std::string spd_order = write_temp_file("bad/order.spd", "400 1.0\n500 1.0\n450 1.0\n");
    std::string spd_word = write_temp_file("bad/word.spd", "400 1.0\n500 one\n");
    std::string spd_empty = write_temp_file("bad/empty.spd", "# nothing\n");
    std::string spd_nan = write_temp_file("bad/first-nan.spd", "# a bad first sample\nnan 1.0\n500 1.0\n");
    std::string spd_dark = write_temp_file("bad/negative.spd", "400 1.0\n500 -1.0\n");
    const Case cases[] = {
        {"spectrum-pair.xml", bsdf("diffuse", "<spectrum name=\"reflectance\" value=\"400:0.5, 500\"/>"), "'500' is not a wavelength:value pair", "spectrum-pair.xml:4:"},
        {"spectrum-one-pair.xml", bsdf("diffuse", "<spectrum name=\"reflectance\" value=\"400:0.5\"/>"), "at least two wavelengths", "spectrum-one-pair.xml:4:"},
        {"spectrum-order.xml", bsdf("diffuse", "<spectrum name=\"reflectance\" value=\"500:0.5, 400:0.5\"/>"), "wavelengths must increase", "spectrum-order.xml:4:"},
        {"spectrum-bright.xml", bsdf("diffuse", "<spectrum name=\"reflectance\" value=\"400:0.5, 500:1.5\"/>"), "values must lie in [0, 1]", "spectrum-bright.xml:4:"},
        {"spectrum-negative-k.xml", bsdf("conductor", "<spectrum name=\"k\" value=\"400:0.5, 500:-1\"/>"), "must not be negative", "spectrum-negative-k.xml:4:"},
        {"spectrum-nan.xml", bsdf("conductor", "<spectrum name=\"eta\" value=\"400:nan, 500:1\"/>"), "must be finite", "spectrum-nan.xml:4:"},
        {"spectrum-both.xml", bsdf("conductor", "<spectrum name=\"eta\" value=\"1\" filename=\"" + spd3 + "\"/>"), "a value or a filename, not both", "spectrum-both.xml:4:"},
        {"spectrum-missing.xml", bsdf("conductor", "<spectrum name=\"eta\" filename=\"nowhere.spd\"/>"), "spectrum file not found", "spectrum-missing.xml:4:"},
        {"spectrum-three.xml", bsdf("conductor", "<spectrum name=\"eta\" filename=\"" + spd3 + "\"/>"), "a line needs a wavelength and a value", "three.spd:3:"},
        {"spectrum-file-order.xml", bsdf("conductor", "<spectrum name=\"eta\" filename=\"" + spd_order + "\"/>"), "wavelengths must increase", "order.spd:3:"},
        {"spectrum-word.xml", bsdf("conductor", "<spectrum name=\"eta\" filename=\"" + spd_word + "\"/>"), "is not a wavelength and a value", "word.spd:2:"},
        {"spectrum-empty.xml", bsdf("conductor", "<spectrum name=\"eta\" filename=\"" + spd_empty + "\"/>"), "at least two wavelengths", "empty.spd"},
        {"spectrum-first-nan.xml", bsdf("conductor", "<spectrum name=\"eta\" filename=\"" + spd_nan + "\"/>"), "must be finite", "first-nan.spd:2:"},
        {"spectrum-file-negative.xml", bsdf("conductor", "<spectrum name=\"k\" filename=\"" + spd_dark + "\"/>"), "must not be negative", "(in "},
    };
    for (const Case& c : cases) {
        std::string e = error(c.name, c.text);
        INFO(c.name << ": " << e);
        CHECK(e.find(c.needle) != std::string::npos);
        CHECK(e.find(c.where) != std::string::npos);
    }
}
