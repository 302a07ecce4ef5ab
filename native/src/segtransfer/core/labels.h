#pragma once
//! \file labels.h
//! Part labels: one integer per polygon (or triangle) plus optional part names.

#include <string>
#include <vector>

namespace segtransfer {

constexpr int kUnassigned = -1;  //!< label of a face in no part

//! One label per element (-1 = unassigned) and, optionally, a name per label value.
//! When `names` is non-empty, every label value v >= 0 satisfies v < names.size().
struct Labels {
    std::vector<int> ids;            //!< per polygon (or per triangle, where a stage says so)
    std::vector<std::string> names;  //!< names[v] is the part name of label value v; may be empty

    bool has_names() const { return !names.empty(); }
    //! Number of distinct label values (max id + 1, or names.size() when named).
    int part_count() const;
};

}  // namespace segtransfer
