// The house's rules, checked on the source tree: an algorithm is a room of its own. Its name (and
// its aliases) is spelled in a string only by its own family's files (host/render/integrators/
// <family>.h/.cpp, and cl/integrators/<family>.h where the family has entry points of its own);
// the CLI, the benchmarks, the preview and the shared machinery ask the registry instead. And a
// Choice parameter is read through param_enum / param_on, never by the index of its value (the
// enum's order against a kernel's constants is the static_asserts' job, beside each cast).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "render/algorithms.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace caustic;

namespace {

// Every source file of the renderer (not docs/, not tests/), relative to the root.
std::vector<std::string> source_files(const fs::path& root) {
    std::vector<std::string> files;
    for (const char* top : {"host", "cl", "cuda"}) {
        if (!fs::exists(root / top)) continue;
        for (auto& e : fs::recursive_directory_iterator(root / top)) {
            std::string ext = e.path().extension().string();
            if (e.is_regular_file() && (ext == ".h" || ext == ".cpp" || ext == ".cl" || ext == ".cu"))
                files.push_back(fs::relative(e.path(), root).generic_string());
        }
    }
    return files;
}

// The string literals of a file, #include lines left out.
std::vector<std::string> string_literals(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream lines(text);
    std::regex literal(R"re("((?:[^"\\]|\\.)*)")re");
    for (std::string line; std::getline(lines, line);) {
        if (line.find("#include") != std::string::npos) continue;
        for (std::sregex_iterator it(line.begin(), line.end(), literal), end; it != end; ++it) out.push_back((*it)[1]);
    }
    return out;
}

// Whether a literal names the algorithm: is the name, or has it as a word (names that are also
// English words, path and pt, only as the whole literal). word: the name as a word, made once.
bool names(const std::string& literal, const std::string& name, const std::regex& word) {
    if (literal == name) return true;
    if (name == "path" || name == "pt") return false;
    return std::regex_search(literal, word);
}

}  // namespace

TEST_CASE("an algorithm's name is spelled only in its own family's files", "[unit]") {
    fs::path root = test_source_dir();
    std::vector<std::string> files = source_files(root);
    REQUIRE(files.size() > 50);
    std::map<std::string, std::vector<std::string>> literals;
    for (const auto& f : files) literals[f] = string_literals(read_text(root / f));
    for (const AlgorithmInfo& a : algorithms()) {
        // the family: the file under host/render/integrators/ whose registry entry opens with the name
        std::string family;
        for (const auto& f : files)
            if (f.rfind("host/render/integrators/", 0) == 0 && f.size() > 4 && f.substr(f.size() - 4) == ".cpp" &&
                std::regex_search(read_text(root / f), std::regex("\\{\\s*\"" + a.name + "\",\\s*\\{")))
                family = fs::path(f).stem().string();
        INFO(a.name);
        REQUIRE_FALSE(family.empty());
        std::set<std::string> own = {"host/render/integrators/" + family + ".h", "host/render/integrators/" + family + ".cpp",
                                     "cl/integrators/" + family + ".h"};
        std::vector<std::string> spellings = a.aliases;
        spellings.push_back(a.name);
        std::vector<std::regex> words;
        for (const auto& n : spellings) words.emplace_back("(^|[^A-Za-z0-9_])" + n + "([^A-Za-z0-9_]|$)");
        for (const auto& f : files) {
            if (own.count(f)) continue;
            for (const auto& lit : literals[f])
                for (size_t i = 0; i < spellings.size(); ++i)
                    if (names(lit, spellings[i], words[i])) FAIL_CHECK(f << " spells \"" << spellings[i] << "\" in \"" << lit << "\"");
        }
    }
}

TEST_CASE("a choice parameter is read typed, never by its index", "[unit]") {
    fs::path root = test_source_dir();
    std::regex by_index(R"(param_choice(_index)?\s*\()");
    for (const auto& f : source_files(root)) {
        if (f == "host/render/algorithms.h" || f == "host/render/algorithms.cpp") continue;  // where param_enum is made
        INFO(f);
        CHECK_FALSE(std::regex_search(read_text(root / f), by_index));
    }
}

TEST_CASE("the registry names one default and one reference, and lists names as a message does", "[unit]") {
    int defaults = 0, references = 0;
    for (const AlgorithmInfo& a : algorithms()) {
        defaults += a.is_default;
        references += a.is_reference;
    }
    CHECK(defaults == 1);
    CHECK(references == 1);
    CHECK(default_algorithm().is_default);
    CHECK(reference_algorithm().is_reference);
    CHECK(&algorithm_or_default("") == &default_algorithm());
    CHECK(find_algorithm("") == nullptr);  // an empty name is no algorithm: only a scene without <integrator> means the default
    CHECK_THROWS(require_algorithm(""));
    const std::string first = algorithms()[0].name, second = algorithms()[1].name, third = algorithms()[2].name;
    CHECK(algorithm_names([&](const AlgorithmInfo& a) { return a.name == first; }) == first);
    CHECK(algorithm_names([&](const AlgorithmInfo& a) { return a.name == first || a.name == second; }) == first + " or " + second);
    CHECK(algorithm_names([&](const AlgorithmInfo& a) { return a.name == first || a.name == second || a.name == third; }) ==
          first + ", " + second + " or " + third);
    CHECK(&first_algorithm([&](const AlgorithmInfo& a) { return a.name == second; }) == &algorithms()[1]);
    CHECK_THROWS_AS(first_algorithm([](const AlgorithmInfo&) { return false; }), std::logic_error);
}
