// The documentation a user reads names only what the repository has: every relative Markdown
// link and every `path` in backticks that starts with one of the repository's folders, in the
// README and docs/*.md, exists.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "test_support.h"

namespace fs = std::filesystem;

namespace {

bool is_placeholder(const std::string& p) {
    // SCENE, PREFIX, N, *, <...>, ... stand for what the reader fills in
    return p.find_first_of("*<>{}$") != std::string::npos || p.find("...") != std::string::npos ||
           std::regex_search(p, std::regex("(^|/)[A-Z][A-Z_]+([./-]|$)"));
}

std::vector<std::string> missing_paths(const fs::path& file, const fs::path& root) {
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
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
