#pragma once
// `segtransfer bench --defect KIND`: realistic defects (tests/fixtures/defects.h) applied to a
// benchmark mesh at run time, its labels carried over as the ground truth.

#include "segtransfer/core/labels.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/mesh/intake.h"

#include <string>

namespace segtransfer::cli {

//! A mesh with per-polygon labels.
struct LabelledMesh {
    Mesh mesh;
    Labels labels;
};

//! The names `--defect` accepts, comma-separated, for --help.
std::string defect_choices();

//! True for a name defect_choices() lists.
bool is_defect_name(const std::string& name);

//! Applies the defect `kind` (a name of defect_choices(); InputError otherwise) to `mesh`
//! labelled per polygon by `labels`; the result is read back through intake with `intake`
//! (non-manifold edges allowed: the defect makes them on purpose). `seed` picks the random
//! choices (eye places, seam planes, fin edges).
//! With `write_stem` non-empty, the defective polygons are also written as write_stem + ".obj"
//! with their ground truth in write_stem + ".seg", to look at.
LabelledMesh apply_defect(const Mesh& mesh, const Labels& labels, const std::string& kind,
                          unsigned seed, IntakeOptions intake, const std::string& write_stem = {});

}  // namespace segtransfer::cli
