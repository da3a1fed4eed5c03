/** @file
Text helpers shared by the readers of user input (parameter, scenario, grid
and data files): reading a file whole, "did you mean" hints, and numbers
formatted so that they read back exactly. The YAML ones are io/YamlSupport.h. */
#pragma once

#include <string>
#include <vector>

/// Helpers shared by the parameter and scenario readers (not a stable API).
namespace amt::detail {

/// Whole file as text. @throws InputError(path, 0, "", ...) if missing/unreadable
std::string readTextFile(const std::string& path);

/// Edit distance (Levenshtein with adjacent transpositions).
int editDistance(const std::string& a, const std::string& b);
/// Closest candidate within maxDist, or "" (ties: first candidate).
std::string closest(const std::string& s, const std::vector<std::string>& candidates, int maxDist = 2);
/// " (did you mean 'X'?)" or "".
std::string didYouMean(const std::string& s, const std::vector<std::string>& candidates);

/// A double formatted for messages and files: shortest text that reads back exactly.
std::string fmtNum(double v);

}  // namespace amt::detail
