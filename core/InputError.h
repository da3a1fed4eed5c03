/** @file
Error type for every user input of amtsim: parameter files, scenario files and
`--set key=value` assignments. The message is a single line that a user (or an
editor's error parser) can act on: `FILE:LINE: KEY: RULE`. */
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace amt {

/** An invalid user input. what() is ONE line, `FILE:LINE: KEY: RULE`, where the
    unknown parts are left out, e.g. `FILE: KEY: RULE`, `--set: KEY: RULE` or
    `KEY: RULE`. File is a path or an origin label (such as `--set`); line is
    1-based, <= 0 meaning unknown; key is the dotted parameter or scenario key;
    rule says what is wrong and, where possible, what would be right. */
class InputError : public std::runtime_error {
public:
    InputError(std::string file, int line, std::string key, std::string rule)
        : std::runtime_error(compose(file, line, key, rule)),
          file_(std::move(file)),
          line_(line > 0 ? line : 0),
          key_(std::move(key)),
          rule_(std::move(rule)) {}

    /// File path or origin label; empty when unknown.
    const std::string& file() const noexcept { return file_; }
    /// 1-based line number; 0 when unknown.
    int line() const noexcept { return line_; }
    /// Dotted key (e.g. `drivetrain.kcg`); empty when the error is not about one key.
    const std::string& key() const noexcept { return key_; }
    /// The broken rule, in words.
    const std::string& rule() const noexcept { return rule_; }

    /** Independent errors found in the same input after this one (each one line, like
        what()), so a user mends a file in one pass; what() stays the first error. */
    const std::vector<std::string>& further() const noexcept { return further_; }
    /// This error with `more` (their what()) appended to further().
    InputError& withFurther(const std::vector<InputError>& more) {
        for (const InputError& e : more) further_.push_back(e.what());
        return *this;
    }
    /// what() then further(): the lines to report, one per error.
    std::vector<std::string> lines() const {
        std::vector<std::string> l{what()};
        l.insert(l.end(), further_.begin(), further_.end());
        return l;
    }

private:
    // Newlines would break the one-line contract (yaml-cpp and exceptions
    // from deeper layers may carry them), so they are folded into spaces.
    static std::string oneLine(std::string s) {
        for (char& c : s)
            if (c == '\n' || c == '\r') c = ' ';
        return s;
    }

    static std::string compose(const std::string& file, int line, const std::string& key, const std::string& rule) {
        std::string location = oneLine(file);
        if (line > 0) location += (location.empty() ? "line " : ":") + std::to_string(line);
        std::string msg;
        for (const std::string& part : {location, oneLine(key), oneLine(rule)}) {
            if (part.empty()) continue;
            if (!msg.empty()) msg += ": ";
            msg += part;
        }
        return msg;
    }

    std::string file_;
    int line_;
    std::string key_;
    std::string rule_;
    std::vector<std::string> further_;
};

}  // namespace amt
