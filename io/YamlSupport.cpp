#include "io/YamlSupport.h"

#include "core/InputError.h"

#include <fmt/format.h>
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

namespace amt::detail {

int lineOf(const YAML::Node& n) {
    if (!n.IsDefined()) return 0;
    const int l = n.Mark().line;
    return l >= 0 ? l + 1 : 0;  // yaml-cpp marks are 0-based, -1 when not parsed
}

namespace {
/** True if 1-based line `line` of `text` has a tab among its leading blanks (yaml-cpp's own
message, e.g. "illegal map value", does not say so). */
bool tabInIndentation(const std::string& text, int line) {
    if (line < 1) return false;
    std::size_t b = 0;
    for (int l = 1; l < line; ++l) {
        b = text.find('\n', b);
        if (b == std::string::npos) return false;
        ++b;
    }
    const std::size_t e = text.find_first_not_of(" \t", b);
    return text.substr(b, (e == std::string::npos ? text.size() : e) - b).find('\t') != std::string::npos;
}
}  // namespace

YAML::Node parseYaml(const std::string& text, const std::string& origin) {
    try {
        return YAML::Load(text);
    } catch (const YAML::Exception& e) {
        const int line = e.mark.line >= 0 ? e.mark.line + 1 : 0;
        throw InputError(origin, line, "",
                         "YAML syntax error: " +
                             (tabInIndentation(text, line) ? "tab in indentation (YAML indents with spaces)" : e.msg));
    }
}

std::string describe(const YAML::Node& n) {
    if (!n.IsDefined() || n.IsNull()) return "nothing (null)";
    if (n.IsMap()) return "a map";
    if (n.IsSequence()) return "a list";
    if (n.Tag() == "!") return "the string \"" + n.Scalar() + "\"";
    return "'" + n.Scalar() + "'";
}

double toNumber(const YAML::Node& n, const std::string& file, int line, const std::string& key,
                const std::string& what) {
    const int ln = (n.IsDefined() && !n.IsNull() && lineOf(n) > 0) ? lineOf(n) : line;
    const std::string pre = what.empty() ? "" : what + ": ";
    if (!n.IsDefined() || n.IsNull() || !n.IsScalar())
        throw InputError(file, ln, key, pre + "expected a number, got " + describe(n));
    const std::string& s = n.Scalar();
    if (n.Tag() == "!")  // quoted: the user wrote a string, even if it looks like a number
        throw InputError(file, ln, key, pre + "expected a number, got the quoted string \"" + s + "\"");
    std::string lower = s;
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
    if (lower == ".nan" || lower == ".inf" || lower == "+.inf" || lower == "-.inf")
        throw InputError(file, ln, key, pre + "must be a finite number, got " + s);
    // from_chars: locale-independent and whole-string; YAML allows a leading '+'.
    const char* b = s.data();
    const char* e = s.data() + s.size();
    if (b != e && *b == '+') ++b;
    double v = 0.0;
    const auto res = std::from_chars(b, e, v, std::chars_format::general);
    if (b == e || res.ec == std::errc::invalid_argument || res.ptr != e)
        throw InputError(file, ln, key, pre + "expected a number, got " + describe(n));
    if (res.ec == std::errc::result_out_of_range || !std::isfinite(v))
        throw InputError(file, ln, key, pre + "must be a finite number, got " + s);
    return v;
}

Rows toRows(const YAML::Node& n, const std::string& file, int line, const std::string& key, const std::string& xName) {
    const int ln = (n.IsDefined() && !n.IsNull() && lineOf(n) > 0) ? lineOf(n) : line;
    if (!n.IsSequence())
        throw InputError(file, ln, key, "expected a table [[" + xName + ", value], ...], got " + describe(n));
    Rows r;
    for (std::size_t i = 0; i < n.size(); ++i) {
        const YAML::Node row = n[i];
        const int rl = lineOf(row) > 0 ? lineOf(row) : ln;
        const std::string rowName = fmt::format("row {}", i + 1);
        if (!row.IsSequence() || row.size() != 2)
            throw InputError(file, rl, key,
                             rowName + ": expected a pair [" + xName + ", value], got " +
                                 (row.IsSequence() ? fmt::format("a list of {} items", row.size()) : describe(row)));
        const double x = toNumber(row[0], file, rl, key, rowName);
        const double y = toNumber(row[1], file, rl, key, rowName);
        if (!r.x.empty() && !(x > r.x.back()))
            throw InputError(file, rl, key,
                             rowName + ": " + xName + " = " + fmtNum(x) + " is not greater than the previous row's " +
                                 fmtNum(r.x.back()) + " (" + xName + " must be strictly increasing)");
        r.x.push_back(x);
        r.y.push_back(y);
        r.lines.push_back(rl);
    }
    return r;
}

}  // namespace amt::detail
