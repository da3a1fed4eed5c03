#include "core/Text.h"

#include "core/InputError.h"

#include <fmt/format.h>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace amt::detail {

std::string readTextFile(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw InputError(path, 0, "", "cannot open file: no such file");
    if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "", "cannot read file: it is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, 0, "", "cannot open file: permission denied or unreadable");
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw InputError(path, 0, "", "cannot read file: I/O error");
    return ss.str();
}

int editDistance(const std::string& a, const std::string& b) {
    // Optimal string alignment: Levenshtein plus adjacent transposition, the
    // commonest typo (kgc for kcg).
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
    for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t j = 1; j <= m; ++j) {
            const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

std::string closest(const std::string& s, const std::vector<std::string>& candidates, int maxDist) {
    std::string best;
    int bestD = maxDist + 1;
    for (const std::string& c : candidates) {
        const int d = editDistance(s, c);
        if (d < bestD) {
            bestD = d;
            best = c;
        }
    }
    return best;
}

std::string didYouMean(const std::string& s, const std::vector<std::string>& candidates) {
    const std::string c = closest(s, candidates);
    return c.empty() ? "" : " (did you mean '" + c + "'?)";
}

std::string fmtNum(double v) { return fmt::format("{}", v); }

}  // namespace amt::detail
