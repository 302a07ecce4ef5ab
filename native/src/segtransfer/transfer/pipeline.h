#pragma once
//! \file pipeline.h
//! The whole transfer: one source (analysed once) onto many targets, in parallel, by the chosen
//! method. Every entry point (CLI, Python, the add-on) goes through here.

#include "segtransfer/align/nearest.h"
#include "segtransfer/core/labels.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/progress.h"
#include "segtransfer/core/report.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/proxy/proxy.h"
#include "segtransfer/transfer/auto_method.h"
#include "segtransfer/transfer/border_snap.h"
#include "segtransfer/transfer/skeleton_method.h"

#include <nlohmann/json.hpp>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace segtransfer {

//! Options of the whole transfer; the JSON form (presets) has one object per stage, keyed by the
//! stage name, plus the top-level fields.
struct TransferOptions {
    std::string method = "auto";  //!< "auto" (both below, the more plausible per target), "nearest" (rigid alignment + nearest surface point) or "skeleton" (skeleton correspondence, thesis ch. 3-5)
    int jobs = 0;                    //!< targets processed at once; 0 = one per core
    IntakeOptions intake;            //!< mesh intake (validation, repair)
    AlignOptions align;              //!< rigid alignment of the `nearest` method
    AnalysisOptions analysis;        //!< MSP, MSP gradient, AGD, feature (`skeleton` method)
    SkeletonOptions skeleton;        //!< MSP curve skeleton (`skeleton` method)
    CorrespondOptions correspond;    //!< skeleton correspondence (`skeleton` method)
    SkeletonTransferOptions skeleton_transfer;  //!< labels from the correspondence (`skeleton` method)
    AutoOptions auto_method;         //!< the choice between the two (`auto` method; JSON key "auto")
    ProxyOptions proxy;              //!< watertight proxy of input that is not one closed manifold piece (`skeleton`; `nearest` only relabels small pieces)
    BorderSnapOptions border_snap;   //!< the skeleton chain's result (`skeleton`, and `auto`'s skeleton candidate): its borders moved onto creases and narrow places nearby (border_snap.h)
};

//! The methods this build knows, in the order `--help` lists them.
std::vector<std::string> transfer_methods();

//! JSON <-> options. `options_from_json` starts from `base` and overwrites what `j` names;
//! unknown keys or wrong types are an InputError naming the key.
nlohmann::json options_to_json(const TransferOptions& options);
TransferOptions options_from_json(const nlohmann::json& j, const TransferOptions& base = {});

//! Resolves a preset: an existing file path, or a name looked up as `<name>.json` in the preset
//! folders (`SEGTRANSFER_PRESETS` environment variable, then the project's presets/ folder).
//! Throws InputError for an unknown name (listing the known ones), IoError for a bad file.
nlohmann::json load_preset(const std::string& name_or_path);
//! Names of the presets found in the preset folders.
std::vector<std::string> preset_names();

//! Outcome for one target. On failure `labels` is empty, `error` says why, `error_kind` is
//! "input", "cancelled" or "internal"; the other targets are unaffected.
struct TargetResult {
    bool ok = false;
    std::string error;
    std::string error_kind;
    std::vector<int> labels;  //!< per original polygon of the target, -1 = unassigned
    Report report;
    double seconds = 0;
    //! `auto` only: the labels (per original polygon) of every method that ran, by method name,
    //! so a caller can compare them; the chosen one is also in `labels`.
    std::map<std::string, std::vector<int>> alternatives;
};

//! A source prepared once (validated labels, alignment structures) and reused for every target.
class PreparedSource {
public:
    //! `labels` are per polygon of `source`; names are carried through unchanged.
    PreparedSource(const Mesh& source, const Labels& labels, const TransferOptions& options,
                   Report& report);
    ~PreparedSource();
    PreparedSource(const PreparedSource&) = delete;
    PreparedSource& operator=(const PreparedSource&) = delete;

    //! Transfers onto one target; never throws for per-target problems (see TargetResult) except
    //! CancelledError is reported as error_kind "cancelled".
    TargetResult transfer(const Mesh& target, const Progress& progress) const;
    const Labels& labels() const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

//! Transfers onto every target (in parallel, options.jobs at a time). Progress fractions cover
//! the whole job; after cancellation the targets not yet done come back with error_kind
//! "cancelled". `report` receives the source preparation and a summary.
std::vector<TargetResult> transfer_labels(const Mesh& source, const Labels& labels,
                                          const std::vector<const Mesh*>& targets,
                                          const TransferOptions& options, const Progress& progress,
                                          Report& report);

//! The JSON report of a whole job: source part names, the summary and one entry per target.
nlohmann::json transfer_report_json(const Report& report, const std::vector<TargetResult>& results,
                                    const std::vector<std::string>& target_names,
                                    const Labels& source_labels);

}  // namespace segtransfer
