#include "defects.h"

#include "fixtures/defects.h"
#include "segtransfer/mesh/io.h"

namespace segtransfer::cli {

std::string defect_choices() {
    std::string out;
    for (const auto kind : fixtures::every_defect_kind())
        out += (out.empty() ? "" : ", ") + std::string(fixtures::defect_name(kind));
    return out;
}

bool is_defect_name(const std::string& name) {
    for (const auto kind : fixtures::every_defect_kind())
        if (name == fixtures::defect_name(kind)) return true;
    return false;
}

LabelledMesh apply_defect(const Mesh& mesh, const Labels& labels, const std::string& kind,
                          unsigned seed, IntakeOptions intake, const std::string& write_stem) {
    fixtures::DefectOptions options;
    options.seed = seed;
    const fixtures::DefectiveMesh d = fixtures::make_defective(
        mesh, triangle_labels_from_polygons(mesh, labels.ids), fixtures::parse_defect(kind), options);
    if (!write_stem.empty()) {
        write_mesh_file(write_stem + ".obj", d.soup);
        write_seg(write_stem + ".seg", d.labels);
    }
    intake.allow_non_manifold = true;
    Report report;
    LabelledMesh out;
    out.mesh = intake_polygons(d.soup, intake, report);
    out.labels = Labels{d.labels, labels.names};
    return out;
}

}  // namespace segtransfer::cli
