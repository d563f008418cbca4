// The documentation a user reads names only what the repository has: every relative Markdown
// link and every `path` in backticks that starts with one of the repository's folders, in the
// README and docs/*.md, exists; every integrator parameter of the registry is documented, and the
// defaults of the parameter tables are the registry's.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "render/algorithms.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

bool is_placeholder(const std::string& p) {
    // SCENE, PREFIX, N, *, <...>, ... stand for what the reader fills in
    return p.find_first_of("*<>{}$") != std::string::npos || p.find("...") != std::string::npos ||
           std::regex_search(p, std::regex("(^|/)[A-Z][A-Z_]+([./-]|$)"));
}

std::vector<std::string> missing_paths(const fs::path& file, const fs::path& root) {
    std::string text = read_text(file);
    std::vector<std::string> missing;
    // Markdown links [text](target): relative to the file
    std::regex link(R"(\]\(([^)#\s]+)(#[^)]*)?\))");
    for (std::sregex_iterator it(text.begin(), text.end(), link), end; it != end; ++it) {
        std::string target = (*it)[1];
        if (target.find("://") != std::string::npos || is_placeholder(target)) continue;
        if (!fs::exists(file.parent_path() / target)) missing.push_back(target);
    }
    // `code` that names a repository path: relative to the root
    std::regex code("`([^`\\s]+)`");
    const char* roots[] = {"cl/", "cuda/", "host/", "scenes/", "tests/", "docs/", "scripts/", ".ci/"};
    for (std::sregex_iterator it(text.begin(), text.end(), code), end; it != end; ++it) {
        std::string p = (*it)[1];
        bool repo = false;
        for (const char* r : roots) repo = repo || p.rfind(r, 0) == 0;
        if (!repo || is_placeholder(p)) continue;
        while (!p.empty() && (p.back() == ',' || p.back() == '.' || p.back() == ':' || p.back() == ')')) p.pop_back();
        if (!fs::exists(root / p)) missing.push_back(p);
    }
    return missing;
}

}  // namespace

TEST_CASE("README and docs name only paths that exist in the repository", "[unit]") {
    fs::path root = test_source_dir();
    std::vector<fs::path> files = {root / "README.md"};
    for (const auto& e : fs::directory_iterator(root / "docs"))
        if (e.path().extension() == ".md") files.push_back(e.path());
    for (const auto& f : files) {
        auto missing = missing_paths(f, root);
        std::string list;
        for (const auto& m : missing) list += " " + m;
        INFO(f.filename().string() << " names what is not there:" << list);
        CHECK(missing.empty());
    }
}

TEST_CASE("every integrator parameter is documented; the docs' tables give the registry's defaults", "[unit]") {
    fs::path root = test_source_dir();
    std::string docs = read_text(root / "README.md") + read_text(root / "docs/cli.md") + read_text(root / "docs/photon-mapping.md") +
                       read_text(root / "docs/algorithms.md");
    for (const auto& a : caustic::algorithms())
        for (const auto* p : caustic::params_of(a)) {
            INFO(a.name << "'s parameter " << p->name);
            CHECK((docs.find("`" + p->name + "`") != std::string::npos || docs.find("`" + p->name + "=") != std::string::npos));
        }
    // rows "| `name` | default | ..." of photon-mapping.md's tables: some algorithm reading that
    // name has that default (max_photon_depth, say, is 32 for the photon mappers, 1024 for ptracer)
    std::string tables = read_text(root / "docs/photon-mapping.md");
    std::regex row(R"(\n\| `([a-z_]+)` \| ([^|]+?) \|)");
    int rows = 0;
    for (std::sregex_iterator it(tables.begin(), tables.end(), row), end; it != end; ++it) {
        std::string name = (*it)[1], def = (*it)[2];
        bool known = false, same = false;
        for (const auto& a : caustic::algorithms())
            if (const caustic::ParamSpec* p = a.param(name)) {
                known = true;
                same = same || p->def == def;
            }
        if (!known) continue;  // the algorithms' table, not a parameter's row
        ++rows;
        INFO("photon-mapping.md: `" << name << "` | " << def);
        CHECK(same);
    }
    CHECK(rows >= 40);
}
