// The suite's own layout: a case that can print SKIP: is a ctest entry of its own, so that its
// skip never marks a label whose other cases failed as skipped (tests/CMakeLists.txt).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "test_support.h"

namespace fs = std::filesystem;

TEST_CASE("every case that can skip has a ctest entry of its own", "[unit]") {
    fs::path dir = fs::path(test_source_dir()) / "tests";
    std::string cmake = read_text(dir / "CMakeLists.txt");
    std::regex test_case(R"re(TEST_CASE\("((?:[^"\\]|\\.)*)",\s*"([^"]*)"\))re");
    std::regex one_tag(R"(\[[^\]]+\])");
    size_t skippable = 0;
    for (auto& e : fs::directory_iterator(dir)) {
        if (e.path().extension() != ".cpp" || e.path().filename() == "test_suite_layout.cpp") continue;
        std::string text = read_text(e.path());
        std::vector<std::smatch> cases;
        for (std::sregex_iterator it(text.begin(), text.end(), test_case), end; it != end; ++it) cases.push_back(*it);
        for (size_t i = 0; i < cases.size(); ++i) {
            size_t from = (size_t)cases[i].position(0);
            size_t to = i + 1 < cases.size() ? (size_t)cases[i + 1].position(0) : text.size();
            bool prints_skip = text.substr(from, to - from).find("\"SKIP:") != std::string::npos;
            std::string name = cases[i][1], tags = cases[i][2];
            INFO(e.path().filename().string() << ": \"" << name << "\" " << tags);
            bool may_skip = tags.find("[may-skip]") != std::string::npos;
            CHECK(prints_skip == may_skip);  // tagged exactly when it can skip
            if (!may_skip) continue;
            ++skippable;
            // its own tag, run by an entry of its own that takes SKIP: for a skip
            std::string rest = std::regex_replace(tags, std::regex(R"(\[may-skip\])"), "");
            std::vector<std::string> own_tags;
            for (std::sregex_iterator t(rest.begin(), rest.end(), one_tag), end; t != end; ++t) own_tags.push_back((*t)[0]);
            bool registered = false;
            for (const auto& tag : own_tags)
                registered |= cmake.find("caustic_skippable_test(") != std::string::npos &&
                              std::regex_search(cmake, std::regex("caustic_skippable_test\\([^ ]+ \"\\" + tag.substr(0, tag.size() - 1) + "\\]\""));
            CHECK(registered);
        }
    }
    CHECK(skippable >= 9);
    // no label's entry takes SKIP: for a skip except through caustic_skippable_test
    CHECK(std::regex_search(cmake, std::regex(R"(caustic_test\(gui "\[gui\]~\[may-skip\]")")));
    CHECK(std::regex_search(cmake, std::regex(R"(caustic_test\(ppm "\[ppm\]~\[may-skip\]")")));
}
