#pragma once
//! \file union_find.h
//! The root of a union-find forest (path halving), shared by the stages that group triangles or
//! vertices into connected pieces (eval segments, proxy pieces, cylinder seams, label loops).

#include <vector>

namespace segtransfer {

//! The root of x in the forest `parent` (parent[r] == r at a root); halves the path on the way.
inline int find_root(std::vector<int>& parent, int x) {
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

}  // namespace segtransfer
