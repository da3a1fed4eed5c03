#include "CalibrateCommand.h"

#include "CliChecks.h"
#include "core/InputError.h"
#include "io/OutputFiles.h"
#include "studies/Campaign.h"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

namespace amt {

CalibrateCommand::CalibrateCommand(CLI::App& app) {
    cmd_ = app.add_subcommand(
        "calibrate", "Calibrate a unit bench by bench in the paper's order (a campaign file, docs/identify.md)");
    cmd_->add_option("--campaign", campaign_, "Campaign file (YAML): the steps, their benches, records and keys")
        ->required();
    cmd_->add_option("--threads", threads_, "Parallel replays (default: the number of cores)")
        ->check(nonNegativeNumber());
    cmd_->add_option("--out", outDir_, "Output directory (params.yaml, covariance.json, campaign.json, campaign.md)")
        ->required();
    cmd_->add_flag("--quiet", quiet_, "No progress on stderr and no summary");
}

int CalibrateCommand::run() const {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(outDir_, ec) && !fs::is_directory(outDir_, ec))
        throw InputError("--out", 0, outDir_, "is a file; give the directory to write");
    const Campaign c = Campaign::loadFile(campaign_);
    const auto log = quiet_ ? std::function<void(const std::string&)>()
                            : [](const std::string& s) { std::cerr << "amtsim calibrate: " << s << "\n"; };
    const CampaignResult r = runCampaign(c, threads_, log);
    const std::string yaml = r.paramsYaml(), cov = r.covarianceJson().dump(2) + "\n", json = r.toJson(c).dump(2) + "\n",
                      md = r.toMarkdown(c);
    ensureDirectory(outDir_);
    writeFileAtomically(outDir_ + "/params.yaml", yaml);
    writeFileAtomically(outDir_ + "/covariance.json", cov);
    writeFileAtomically(outDir_ + "/campaign.json", json);
    writeFileAtomically(outDir_ + "/campaign.md", md);
    if (!quiet_) {
        std::cout << fmt::format("calibrate {}: {} step(s), {} key(s) identified\n", c.name, c.steps.size(),
                                 r.covariance.keys.size());
        for (std::size_t i = 0; i < r.covariance.keys.size(); ++i)
            std::cout << fmt::format("  {} = {:.6g} +- {:.3g}\n", r.covariance.keys[i],
                                     r.calibrated.get(r.covariance.keys[i]),
                                     std::sqrt(r.covariance.covariance(Eigen::Index(i), Eigen::Index(i))));
        for (const std::string& k : r.unidentified) std::cout << "  " << k << ": not identified (start kept)\n";
        std::cout << fmt::format("wrote {}/params.yaml, covariance.json, campaign.json, campaign.md\n", outDir_);
    }
    return 0;
}

}  // namespace amt
