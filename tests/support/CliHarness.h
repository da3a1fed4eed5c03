// Shared helpers of the end-to-end tests that run the built amtsim program.
// Define AMT_CLI_SUITE (the scratch folder name) before including.
#pragma once

#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace amt::testing {

namespace fs = std::filesystem;

inline const std::string kAmtsim = std::string(AMT_BINARY_DIR) + "/amtsim";

/** Exit status and captured streams of one amtsim run. */
struct Result {
    int status;
    std::string out, err;
};

inline std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/** A fresh, empty scratch directory under the build tree. */
inline fs::path scratch(const std::string& name) {
    const fs::path d = fs::path(AMT_BINARY_DIR) / AMT_CLI_SUITE / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

/** Runs `env amtsim args`, capturing stdout/stderr into `dir`. */
inline Result run(const std::string& args, const fs::path& dir, const std::string& env = "") {
    const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
    const std::string cmd = env + kAmtsim + " " + args + " >" + out.string() + " 2>" + err.string();
    const int rc = std::system(cmd.c_str());
    return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(out), slurp(err)};
}

inline void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace amt::testing
