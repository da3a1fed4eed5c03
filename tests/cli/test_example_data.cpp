// The shipped example records (examples/data/) are what the commands of their
// README make: each `amtsim synth` line of examples/data/README.md is rerun
// into a scratch folder and its CSV and sidecar compared byte for byte.
#define AMT_CLI_SUITE "test_example_data"
#include "support/CliHarness.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace amt::testing;

const fs::path kData = fs::path(AMT_SOURCE_DIR) / "examples/data";

/** Replaces every `from` in s by `to`. */
std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
    return s;
}

}  // namespace

TEST(ExampleData, TheRecordsAreWhatTheirReadmeCommandsMake) {
    const fs::path d = scratch("synth");
    std::istringstream readme(slurp(kData / "README.md"));
    const std::string prefix = "    amtsim synth ";
    int commands = 0;
    for (std::string line; std::getline(readme, line);) {
        if (line.compare(0, prefix.size(), prefix) != 0) continue;
        const std::size_t out = line.find("--out examples/data/");
        ASSERT_NE(out, std::string::npos) << line;
        const std::string name = fs::path(line.substr(out + 6)).stem().string();
        std::string args = line.substr(4 + 7);  // after "    amtsim "
        args = replaceAll(args, "--out examples/data/", "--out " + d.string() + "/");
        args = replaceAll(args, "examples/", std::string(AMT_SOURCE_DIR) + "/examples/");
        const Result r = run(args, d);
        ASSERT_EQ(r.status, 0) << args << " -> " << r.err;
        for (const std::string& ext : {".csv", ".meta.yaml"}) {
            const std::string shipped = slurp(kData / (name + ext)), made = slurp(d / (name + ext));
            EXPECT_FALSE(shipped.empty()) << name + ext;
            EXPECT_TRUE(shipped == made) << name + ext << " differs from what its README command makes";
        }
        ++commands;
    }
    EXPECT_EQ(commands, 2) << "the README's synth commands";
}
