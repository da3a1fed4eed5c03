#include "core/Recorder.h"

#include <fmt/format.h>

#include <stdexcept>

namespace amt {

void Recorder::sample(const SimTK::State& s) {
    if (values_.empty()) {
        values_.resize(signals_.size());
        texts_.resize(signals_.size());
    }
    time_.push_back(s.getTime());
    for (std::size_t i = 0; i < signals_.size(); ++i) {
        values_[i].push_back(signals_[i].value(s));
        if (signals_[i].text) texts_[i].push_back(signals_[i].text(s));
    }
}

int Recorder::findSignal(const std::string& name) const {
    for (std::size_t i = 0; i < signals_.size(); ++i)
        if (signals_[i].name == name) return int(i);
    return -1;
}

const std::vector<double>& Recorder::getColumn(const std::string& name) const {
    const int i = findSignal(name);
    if (i < 0) throw std::out_of_range("no signal '" + name + "'");
    if (values_.empty()) {
        static const std::vector<double> none;
        return none;
    }
    return values_[i];
}

const std::vector<std::string>& Recorder::getTextColumn(const std::string& name) const {
    const int i = findSignal(name);
    if (i < 0 || !signals_[i].text) throw std::out_of_range("no discrete signal '" + name + "'");
    if (texts_.empty()) {
        static const std::vector<std::string> none;
        return none;
    }
    return texts_[i];
}

std::string Recorder::toCsv() const {
    std::string out = "time";
    for (const Signal& sg : signals_) out += "," + sg.name;
    out += "\n";
    for (std::size_t r = 0; r < time_.size(); ++r) {
        out += fmt::format("{:.10g}", time_[r]);
        for (std::size_t i = 0; i < signals_.size(); ++i) {
            if (signals_[i].text)
                out += "," + texts_[i][r];
            else
                out += fmt::format(",{:.10g}", values_[i][r]);
        }
        out += "\n";
    }
    return out;
}

}  // namespace amt
