#include "studies/Campaign.h"

#include "core/InputError.h"
#include "io/ParameterFile.h"
#include "io/YamlSupport.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

namespace amt {

int campaignStage(const Scenario& sc, SubsystemKind sub) {
    if (sub == SubsystemKind::Gearbox) return sc.rig == RigKind::ValveBench ? 0 : 1;
    if (sub == SubsystemKind::Clutch) return 2;
    if (sub == SubsystemKind::Drivetrain || !sc.rig) return 4;
    switch (*sc.rig) {
        case RigKind::ValveBench: return 0;
        case RigKind::GearActuator:
        case RigKind::GearActuatorMechanics: return 1;
        case RigKind::ClutchActuator: return 2;
        case RigKind::ClutchDyno: return 3;
    }
    return 4;
}

const char* campaignStageName(int stage) {
    static const char* names[] = {"valve and pipeline", "actuator mechanics", "clutch actuator", "clutch dyno",
                                  "drivetrain"};
    return names[std::clamp(stage, 0, 4)];
}

namespace {

/** A sequence of strings (or one string). */
std::vector<std::string> strings(const YAML::Node& n, const std::string& file, const std::string& key) {
    std::vector<std::string> out;
    if (n.IsScalar()) return {n.as<std::string>()};
    if (!n.IsSequence() || n.size() == 0)
        throw InputError(file, detail::lineOf(n), key, "expected a list, e.g. [a, b], got " + detail::describe(n));
    for (const YAML::Node& e : n) {
        if (!e.IsScalar())
            throw InputError(file, detail::lineOf(e), key, "expected a name, got " + detail::describe(e));
        out.push_back(e.as<std::string>());
    }
    return out;
}

void checkKeys(const YAML::Node& n, const std::vector<std::string>& allowed, const std::string& file,
               const std::string& prefix) {
    for (const auto& kv : n) {
        const std::string k = kv.first.as<std::string>();
        if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
            throw InputError(file, detail::lineOf(kv.first), prefix + k,
                             "unknown key" + detail::didYouMean(k, allowed));
    }
}

/** An error of a file a step names, located at the step's line of the campaign when it has none of its own. */
template <class F>
auto located(const std::string& file, int line, const std::string& key, F&& f) {
    try {
        return f();
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        throw InputError(file, line, key, e.what());
    }
}

CampaignStep readStep(const YAML::Node& s, std::size_t i, const std::string& file, const std::filesystem::path& dir,
                      const Parameters& start) {
    const std::string at = fmt::format("steps[{}].", i + 1);
    if (!s.IsMap()) throw InputError(file, detail::lineOf(s), at, "expected a map, got " + detail::describe(s));
    checkKeys(s, {"name", "scenario", "subsystem", "data", "fit", "nuisance", "max_evals"}, file, at);
    CampaignStep st;
    st.line = detail::lineOf(s);
    for (const char* req : {"scenario", "data", "fit"})
        if (!s[req]) throw InputError(file, st.line, at + req, "missing");
    const auto path = [&](const YAML::Node& n) { return (dir / n.as<std::string>()).lexically_normal().string(); };
    st.scenario = Scenario::loadFile(path(s["scenario"]));
    if (s["subsystem"]) {
        try {
            st.subsystem = parseSubsystem(s["subsystem"].as<std::string>());
        } catch (const InputError& e) {
            throw InputError(file, detail::lineOf(s["subsystem"]), at + "subsystem", e.rule());
        }
    }
    st.stage = campaignStage(st.scenario, st.subsystem);
    st.name = s["name"] ? s["name"].as<std::string>() : campaignStageName(st.stage);
    for (const std::string& d : strings(s["data"], file, at + "data"))
        st.data.push_back(MeasuredData::readFile((dir / d).lexically_normal().string()));
    st.fit = strings(s["fit"], file, at + "fit");
    Parameters q = start;
    st.scenario.applyParameterOverrides(q);
    for (const std::string& k : st.fit) {
        try {
            const ParamInfo* pi = Parameters::info(k);
            (void)Parameters::fitRange(k, pi && pi->type == ParamInfo::Type::Scalar ? q.get(k) : 1.0);
        } catch (const InputError& e) {
            throw InputError(file, detail::lineOf(s["fit"]), at + "fit",
                             e.key().empty() ? e.rule() : e.key() + ": " + e.rule());
        }
    }
    if (s["nuisance"]) {
        st.nuisance = strings(s["nuisance"], file, at + "nuisance");
        for (const std::string& k : st.nuisance)
            if (!Parameters::info(k) || Parameters::info(k)->type != ParamInfo::Type::Scalar)
                throw InputError(file, detail::lineOf(s["nuisance"]), at + "nuisance",
                                 k + ": not a scalar parameter key");
    }
    if (s["max_evals"]) {
        const double v = detail::toNumber(s["max_evals"], file, detail::lineOf(s["max_evals"]), at + "max_evals");
        if (!(v >= 1 && v == std::floor(v)))
            throw InputError(file, detail::lineOf(s["max_evals"]), at + "max_evals", "must be a whole number >= 1");
        st.maxEvaluations = int(v);
    }
    return st;
}

}  // namespace

Campaign Campaign::loadFile(const std::string& path) {
    const YAML::Node root = detail::parseYaml(detail::readTextFile(path), path);
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    if (!root.IsMap()) throw InputError(path, 1, "", "expected a map with `steps:`, got " + detail::describe(root));
    checkKeys(root, {"name", "params", "tolerance", "steps"}, path, "");
    Campaign c;
    c.origin = path;
    c.name = root["name"] ? root["name"].as<std::string>() : std::filesystem::path(path).stem().string();
    c.start = Parameters::defaults();
    if (root["params"])
        loadParameterFile(c.start, (dir / root["params"].as<std::string>()).lexically_normal().string());
    c.start.validate();
    if (root["tolerance"]) {
        c.tolerance = detail::toNumber(root["tolerance"], path, detail::lineOf(root["tolerance"]), "tolerance");
        if (!(c.tolerance >= 0 && c.tolerance <= kMaxPerturbSpread))
            throw InputError(
                path, detail::lineOf(root["tolerance"]), "tolerance",
                fmt::format("must be in [0, {}] (relative half-width of the unfitted parameters' tolerance)",
                            kMaxPerturbSpread));
    }
    const YAML::Node steps = root["steps"];
    if (!steps || !steps.IsSequence() || steps.size() == 0)
        throw InputError(path, detail::lineOf(root), "steps", "missing: a list of bench steps");
    std::map<std::string, std::size_t> fittedIn;
    for (std::size_t i = 0; i < steps.size(); ++i) {
        CampaignStep st = readStep(steps[i], i, path, dir, c.start);
        const std::string at = fmt::format("steps[{}]", i + 1);
        if (!c.steps.empty() && st.stage < c.steps.back().stage)
            throw InputError(
                path, st.line, at,
                fmt::format("a {} step after a {} step: the paper's order is valve and pipeline → actuator "
                            "mechanics → clutch actuator → clutch dyno → drivetrain",
                            campaignStageName(st.stage), campaignStageName(c.steps.back().stage)));
        for (const std::string& k : st.fit) {
            if (fittedIn.count(k))
                throw InputError(path, st.line, at + ".fit",
                                 fmt::format("{}: already fitted in steps[{}]", k, fittedIn[k] + 1));
            fittedIn[k] = i;
        }
        c.steps.push_back(std::move(st));
    }
    return c;
}

CampaignResult runCampaign(const Campaign& c, int threads, const std::function<void(const std::string&)>& log) {
    CampaignResult r;
    r.calibrated = c.start;
    r.tolerance = c.tolerance;
    for (std::size_t i = 0; i < c.steps.size(); ++i) {
        const CampaignStep& st = c.steps[i];
        if (log)
            log(fmt::format("step {}/{}: {} ({}), fitting {}", i + 1, c.steps.size(), st.name, st.scenario.modelName(),
                            fmt::join(st.fit, ", ")));
        Parameters q = r.calibrated;
        st.scenario.applyParameterOverrides(q);
        for (const std::string& k : r.covariance.keys) Parameters::info(k)->scalar(q) = r.calibrated.get(k);
        q.validate();
        IdentifyOptions o;
        o.keys = st.fit;
        o.subsystem = st.subsystem;
        o.fit.threads = threads;
        o.fit.maxEvaluations = st.maxEvaluations;
        o.tolerance = c.tolerance;
        o.nuisance = st.nuisance;
        o.known = r.covariance;
        if (log) o.log = [&](const std::string& s) { log("  " + s); };
        IdentifyResult id = identifyParameters(q, st.scenario, st.data, o);

        // The campaign's covariance grows by the identified keys (file comment).
        const ParameterCovariance& P = r.covariance;
        const Uncertainty& u = id.uncertainty;
        std::vector<std::size_t> det;
        for (std::size_t j = 0; j < st.fit.size(); ++j) {
            if (id.identified(j)) {
                det.push_back(j);
                Parameters::info(st.fit[j])->scalar(r.calibrated) = id.fit.value[j];
            } else
                r.unidentified.push_back(st.fit[j]);
        }
        const Eigen::Index nK = Eigen::Index(P.keys.size()), nT = Eigen::Index(det.size());
        Eigen::MatrixXd cross = Eigen::MatrixXd::Zero(nT, nK);  // Cov(θ, K)
        for (Eigen::Index a = 0; a < nT; ++a)
            for (std::size_t col = 0; col < u.nuisanceKeys.size(); ++col) {
                const int kk = P.indexOf(u.nuisanceKeys[col]);
                if (kk < 0) continue;
                for (Eigen::Index b = 0; b < nK; ++b)
                    cross(a, b) += u.toleranceWiden *
                                   u.sensitivity(Eigen::Index(det[std::size_t(a)]), Eigen::Index(col)) *
                                   P.covariance(kk, b);
            }
        // The step's values combined with the keys' prior tolerance (x0 ± tol/√3, independent of all
        // else): C' = (P0⁻¹ + C⁻¹)⁻¹, x' = C'(P0⁻¹x0 + C⁻¹x̂), and Cov(x', K) = C'C⁻¹·Cov(x̂, K). A bench
        // that sees a key less sharply than its tolerance then does not loosen it.
        Eigen::MatrixXd C(nT, nT), P0inv = Eigen::MatrixXd::Zero(nT, nT);
        Eigen::VectorXd xhat(nT), x0(nT);
        for (Eigen::Index a = 0; a < nT; ++a) {
            const std::size_t ja = det[std::size_t(a)];
            xhat[a] = id.fit.value[ja];
            x0[a] = id.fit.initial[ja];
            const double sd = c.tolerance * std::abs(x0[a]) / std::sqrt(3.0);
            P0inv(a, a) = sd > 0 ? 1 / (sd * sd) : 0.0;
            for (Eigen::Index b = 0; b < nT; ++b)
                C(a, b) = u.covariance(Eigen::Index(ja), Eigen::Index(det[std::size_t(b)]));
        }
        Eigen::MatrixXd post = C, gain = Eigen::MatrixXd::Identity(nT, nT);
        if (nT > 0 && c.tolerance > 0) {
            const Eigen::MatrixXd Cinv = C.ldlt().solve(Eigen::MatrixXd::Identity(nT, nT));
            post = (P0inv + Cinv).ldlt().solve(Eigen::MatrixXd::Identity(nT, nT));
            gain = post * Cinv;
            const Eigen::VectorXd x = post * (P0inv * x0 + Cinv * xhat);
            for (Eigen::Index a = 0; a < nT; ++a)
                Parameters::info(st.fit[det[std::size_t(a)]])->scalar(r.calibrated) = x[a];
        }
        cross = gain * cross;
        ParameterCovariance next;
        next.keys = P.keys;
        for (std::size_t j : det) next.keys.push_back(st.fit[j]);
        next.covariance = Eigen::MatrixXd::Zero(nK + nT, nK + nT);
        next.covariance.topLeftCorner(nK, nK) = P.covariance;
        next.covariance.bottomLeftCorner(nT, nK) = cross;
        next.covariance.topRightCorner(nK, nT) = cross.transpose();
        next.covariance.bottomRightCorner(nT, nT) = post;
        r.covariance = std::move(next);
        r.steps.push_back(std::move(id));
    }
    return r;
}

std::string CampaignResult::paramsYaml() const {
    std::map<std::string, std::vector<std::string>> sections;
    std::vector<std::string> order;
    for (std::size_t i = 0; i < covariance.keys.size(); ++i) {
        const ParamInfo* pi = Parameters::info(covariance.keys[i]);
        if (!sections.count(pi->section())) order.push_back(pi->section());
        sections[pi->section()].push_back(fmt::format(
            "  {}: {}  # [{}] calibrated, std. error {:.3g}", pi->symbol(), detail::fmtNum(calibrated.get(pi->key)),
            pi->unit, std::sqrt(covariance.covariance(Eigen::Index(i), Eigen::Index(i)))));
    }
    std::ostringstream y;
    y << "# amtsim calibrate: the unit's parameters identified bench by bench (load with --params; their\n"
         "# covariance: covariance.json, for diagnose --tolerance-from)\n";
    for (const std::string& k : unidentified)
        y << fmt::format("# {}: not identified by the campaign (kept at {}, ±{:g} %)\n", k,
                         detail::fmtNum(calibrated.get(k)), 100 * tolerance);
    for (const std::string& s : order) {
        y << s << ":\n";
        for (const std::string& l : sections[s]) y << l << "\n";
    }
    return y.str();
}

nlohmann::json CampaignResult::covarianceJson() const {
    nlohmann::json j = covariance.toJson();
    std::vector<double> values, se;
    std::vector<std::string> units;
    for (std::size_t i = 0; i < covariance.keys.size(); ++i) {
        values.push_back(calibrated.get(covariance.keys[i]));
        se.push_back(std::sqrt(covariance.covariance(Eigen::Index(i), Eigen::Index(i))));
        units.push_back(Parameters::info(covariance.keys[i])->unit);
    }
    j["values"] = values;
    j["std_errors"] = se;
    j["units"] = units;
    j["unidentified"] = unidentified;
    j["tolerance"] = tolerance;
    return j;
}

nlohmann::json CampaignResult::toJson(const Campaign& c) const {
    nlohmann::json st = nlohmann::json::array();
    for (std::size_t i = 0; i < steps.size(); ++i)
        st.push_back({{"name", c.steps[i].name},
                      {"stage", campaignStageName(c.steps[i].stage)},
                      {"fit", c.steps[i].fit},
                      {"identify", steps[i].toJson()}});
    return {{"campaign", c.name}, {"origin", c.origin}, {"steps", st}, {"covariance", covarianceJson()}};
}

std::string CampaignResult::toMarkdown(const Campaign& c) const {
    std::ostringstream md;
    md << "# Calibration campaign `" << c.name << "`\n\n"
       << "| step | bench | key | value | std. error | identified | RMS after [σ] | misfit |\n"
          "|---|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < steps.size(); ++i) {
        const IdentifyResult& id = steps[i];
        for (std::size_t j = 0; j < id.fit.names.size(); ++j)
            md << fmt::format("| {} {} | {} | `{}` | {:.6g} {} | {:.3g} | {} | {:.3g} | {} |\n", i + 1, c.steps[i].name,
                              campaignStageName(c.steps[i].stage), id.fit.names[j], id.fit.value[j], id.units[j],
                              id.uncertainty.stdError[j], id.identified(j) ? "yes" : "**no** (start kept)", id.fit.rms,
                              id.uncertainty.misfit.flagged ? "**yes**" : "no");
    }
    md << "\nEach step's warnings:\n\n";
    for (std::size_t i = 0; i < steps.size(); ++i)
        for (const std::string& w : steps[i].fit.warnings) md << "- step " << i + 1 << ": " << w << "\n";
    return md.str();
}

}  // namespace amt
