/** @file
YAML helpers shared by the readers of user input (parameter, scenario, grid
and data files): lines of parsed nodes, parsing with located syntax errors,
numbers and [[x, y], ...] tables read with FILE:LINE: KEY: RULE errors. The
non-YAML helpers (core/Text.h) come with them. */
#pragma once

#include "core/Text.h"

#include <yaml-cpp/yaml.h>
#include <string>
#include <vector>

/// Helpers shared by the parameter and scenario readers (not a stable API).
namespace amt::detail {

/// 1-based line of a parsed node; 0 if unknown.
int lineOf(const YAML::Node& n);
/// Parse YAML/JSON text. @throws InputError(origin, line, "", "YAML syntax error: ...")
YAML::Node parseYaml(const std::string& text, const std::string& origin);
/// "a map" / "a sequence" / "a scalar" / "nothing (null)"
std::string describe(const YAML::Node& n);
/** A finite number from a plain scalar. @throws InputError(file, line, key,
    "expected a number, got ...") or (..., "must be finite, got ...") */
double toNumber(const YAML::Node& n, const std::string& file, int line, const std::string& key,
                const std::string& what = "");

/// Rows of a table given as [[x, y], ...], with each row's line.
struct Rows {
    std::vector<double> x, y;
    std::vector<int> lines;
};
/** Parse [[x, y], ...] with finite numbers and strictly increasing x;
    `xName` names the first column in messages ("t", "nc", ...). */
Rows toRows(const YAML::Node& n, const std::string& file, int line, const std::string& key, const std::string& xName);

}  // namespace amt::detail
