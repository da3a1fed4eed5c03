// Helpers shared by the parameter and scenario tests (tests/unit/model/test_parameters.cpp,
// tests/unit/io/test_parameter_file.cpp, tests/unit/io/test_scenario.cpp): input files
// written for a test, located-error expectations and a set whose every key differs from
// its default.
#pragma once

#include "core/InputError.h"
#include "model/Parameters.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace amt::testing {

/** test_tmp/<folder> in the build tree, created. */
inline std::filesystem::path testTmpDir(const std::string& folder) {
    const std::filesystem::path d = std::filesystem::path(AMT_BINARY_DIR) / "test_tmp" / folder;
    std::filesystem::create_directories(d);
    return d;
}

/** Writes `text` to testTmpDir(folder)/name; returns its path. */
inline std::string writeTestFile(const std::string& folder, const std::string& name, const std::string& text) {
    const std::filesystem::path p = testTmpDir(folder) / name;
    std::ofstream(p) << text;
    return p.string();
}

inline bool contains(const std::string& s, const std::string& sub) { return s.find(sub) != std::string::npos; }

/** Run f, expect an InputError located at file:line naming key and containing
    ruleSub; return the message. line <= 0: expect no line number. */
template <class F>
std::string expectError(F&& f, const std::string& file, int line, const std::string& key,
                        const std::string& ruleSub = "") {
    try {
        f();
    } catch (const InputError& e) {
        const std::string w = e.what();
        if (line > 0) {
            EXPECT_TRUE(contains(w, file + ":" + std::to_string(line) + ": ")) << w;
            EXPECT_EQ(e.line(), line) << w;
        } else {
            // No line: the message starts with the file, or with the key when the file is unknown.
            const std::string prefix = !file.empty() ? file + ": " : key + ": ";
            EXPECT_EQ(w.rfind(prefix, 0), 0u) << w;
            EXPECT_EQ(e.line(), 0) << w;
        }
        EXPECT_EQ(e.file(), file) << w;
        EXPECT_EQ(e.key(), key) << w;
        if (!key.empty()) {
            EXPECT_TRUE(contains(w, key + ": ")) << w;
        }
        EXPECT_TRUE(contains(w, ruleSub)) << "expected '" << ruleSub << "' in: " << w;
        EXPECT_FALSE(contains(w, "\n")) << w;
        return w;
    } catch (const std::exception& e) {
        ADD_FAILURE() << "expected InputError, got " << e.what();
        return "";
    }
    ADD_FAILURE() << "expected InputError at " << file << ":" << line << " for " << key;
    return "";
}

/// Distinct, valid, non-default value for a scalar key (for round trips).
inline double perturbed(const ParamInfo& i, double v) {
    if (i.key == "clutch.peak") return 1.25;
    if (i.key == "oil.p_vapour") return -0.95e5;
    if (i.key == "effects.oil_air_fraction") return 0.01;
    if (v == 0.0) return 1.0;
    return v * 1.01;  // scales the threshold chain uniformly, keeps every order relation
}

/// A set where every key differs from its default (and is valid).
inline Parameters perturbedSet() {
    Parameters p;
    for (const ParamInfo& i : Parameters::registry()) {
        switch (i.type) {
            case ParamInfo::Type::Scalar: i.scalar(p) = perturbed(i, i.scalar(p)); break;
            default: break;
        }
    }
    p.clutch.TcM_table = Table1D({0.0, 4000.0, 8000.0}, {0.0, 290.0, 600.5});
    p.clutch.fcb_table = Table1D({0.0, 0.01, 0.0125}, {0.0, 2500.0, 2612.25});
    p.clutch.fcb_coeffs = {5.0e5, -1.0e7, 1.0e9, 3.0e10};
    p.solver.integrator = "rkmerson";
    p.solver.jacobian = "dense";
    p.actuator.stop_law = "compliant";
    return p;
}

}  // namespace amt::testing
