#include "io/GnuplotPng.h"

#include "io/OutputFiles.h"

#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace amt {

std::string gnuplotQuote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += (c == '\'') ? std::string("''") : std::string(1, c);
    return q + "'";
}

std::string gnuplotLevelTics(const std::vector<std::string>& names) {
    std::string tics;
    for (std::size_t l = 0; l < names.size(); ++l)
        tics += (l ? ", " : "") + gnuplotQuote(names[l]) + " " + std::to_string(l);
    return "(" + tics + ")";
}

bool gnuplotAvailable() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

namespace {
bool hasTerminal(const char* term) {
    const std::string cmd = std::string("gnuplot -e \"set terminal ") + term + "\" >/dev/null 2>&1";
    return std::system(cmd.c_str()) == 0;
}
std::string quoteShell(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}
}  // namespace

void renderPngWithGnuplot(const std::string& pngPath, const std::string& plotCommands, int width, int height) {
    if (!gnuplotAvailable())
        throw std::runtime_error("cannot write " + pngPath +
                                 ": gnuplot is not installed (install it, e.g. apt-get install gnuplot-nox)");
    const std::string pid = std::to_string(::getpid());
    const std::string tmpPng = pngPath + ".tmp." + pid;
    const std::string script = pngPath + ".gp.tmp." + pid;
    const char* term = hasTerminal("pngcairo") ? "pngcairo" : "png";
    std::string text = std::string("set terminal ") + term + " size " + std::to_string(width) + "," +
                       std::to_string(height) + "\nset output '" + tmpPng + "'\n" + plotCommands + "\nunset output\n";
    writeFileAtomically(script, text);
    const std::string cmd = "gnuplot " + quoteShell(script) + " 2>&1";
    std::string out;
    FILE* f = ::popen(cmd.c_str(), "r");
    if (!f) {
        std::remove(script.c_str());
        throw std::runtime_error("cannot run gnuplot for " + pngPath);
    }
    char buf[512];
    while (std::fgets(buf, sizeof buf, f)) out += buf;
    const int rc = ::pclose(f);
    std::remove(script.c_str());
    if (rc != 0) {
        std::remove(tmpPng.c_str());
        throw std::runtime_error("gnuplot failed writing " + pngPath + ": " + out);
    }
    if (std::rename(tmpPng.c_str(), pngPath.c_str()) != 0) {
        std::remove(tmpPng.c_str());
        throw std::runtime_error("cannot rename the temporary PNG to " + pngPath);
    }
}

}  // namespace amt
