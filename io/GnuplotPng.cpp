#include "io/GnuplotPng.h"

#include "io/OutputFiles.h"

#include <fmt/format.h>
#include <unistd.h>
#include <cctype>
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

std::string imageFormatOf(const std::string& path) {
    const auto dot = path.find_last_of("./");
    if (dot == std::string::npos || path[dot] != '.') return "";
    std::string ext = path.substr(dot + 1);
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext == "png" || ext == "svg" || ext == "pdf" ? ext : "";
}

namespace {
/** gnuplot writes `path` with `terminal` (a `set terminal` line) through a temporary file and a rename. */
void render(const std::string& path, const std::string& terminal, const std::string& plotCommands) {
    if (!gnuplotAvailable())
        throw std::runtime_error("cannot write " + path +
                                 ": gnuplot is not installed (install it, e.g. apt-get install gnuplot-nox)");
    const std::string pid = std::to_string(::getpid());
    const std::string tmp = path + ".tmp." + pid;
    const std::string script = path + ".gp.tmp." + pid;
    std::string text = terminal + "\nset output '" + tmp + "'\n" + plotCommands + "\nunset output\n";
    writeFileAtomically(script, text);
    const std::string cmd = "gnuplot " + quoteShell(script) + " 2>&1";
    std::string out;
    FILE* f = ::popen(cmd.c_str(), "r");
    if (!f) {
        std::remove(script.c_str());
        throw std::runtime_error("cannot run gnuplot for " + path);
    }
    char buf[512];
    while (std::fgets(buf, sizeof buf, f)) out += buf;
    const int rc = ::pclose(f);
    std::remove(script.c_str());
    if (rc != 0) {
        std::remove(tmp.c_str());
        throw std::runtime_error("gnuplot failed writing " + path + ": " + out);
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::remove(tmp.c_str());
        throw std::runtime_error("cannot rename the temporary file to " + path);
    }
}
}  // namespace

void renderPngWithGnuplot(const std::string& pngPath, const std::string& plotCommands, int width, int height) {
    if (!gnuplotAvailable())  // before probing the terminals
        throw std::runtime_error("cannot write " + pngPath +
                                 ": gnuplot is not installed (install it, e.g. apt-get install gnuplot-nox)");
    const char* term = hasTerminal("pngcairo") ? "pngcairo" : "png";
    render(pngPath,
           std::string("set terminal ") + term + " size " + std::to_string(width) + "," + std::to_string(height),
           plotCommands);
}

void renderImageWithGnuplot(const std::string& path, const std::string& plotCommands, int width, int height) {
    const std::string format = imageFormatOf(path);
    if (format == "png") return renderPngWithGnuplot(path, plotCommands, width, height);
    if (format == "svg")
        return render(path, "set terminal svg size " + std::to_string(width) + "," + std::to_string(height),
                      plotCommands);
    if (format == "pdf")
        return render(path, fmt::format("set terminal pdfcairo size {:.4g}in,{:.4g}in", width / 72.0, height / 72.0),
                      plotCommands);
    throw std::runtime_error("cannot write " + path + ": unknown image type (give a .png, .svg or .pdf file)");
}

}  // namespace amt
