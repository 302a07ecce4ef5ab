#pragma once
//! \file io.h
//! Mesh files (OFF, OBJ, PLY) and label files (.seg, _labels.txt). Errors are IoError naming
//! the file and, for text formats, the line. Writes go to a temporary name in the same folder
//! and are renamed when complete, so a failed write never leaves a partial file.

#include "segtransfer/core/labels.h"
#include "segtransfer/core/mesh.h"

#include <string>
#include <vector>

namespace segtransfer {

//! Reads OFF (the benchmark's `nv nf ne` header included), OBJ or PLY (ASCII and binary) by
//! extension (case-insensitive). Polygons of any size are kept as polygons.
PolygonSoup read_mesh_file(const std::string& path);
//! Writes OFF, OBJ or PLY (ASCII) by extension.
void write_mesh_file(const std::string& path, const PolygonSoup& soup);

//! Reads `.seg` (line i = segment of face i) or `_labels.txt` (name line, then 1-based face
//! indices) by file name; `face_count` is the mesh's polygon count (checked: lengths, ranges).
//! A _labels.txt face listed twice is an error; a face listed nowhere is -1. The same name
//! appearing twice merges into one part.
Labels read_labels_file(const std::string& path, int face_count);
Labels read_seg(const std::string& path, int face_count);
Labels read_labels_txt(const std::string& path, int face_count);

//! Writes one label per line (-1 for unassigned faces).
void write_seg(const std::string& path, const std::vector<int>& labels);
//! Writes `name` / 1-based indices pairs for every named part with at least one face.
void write_labels_txt(const std::string& path, const Labels& labels);

//! Writes `text` to path atomically (temporary file in the same folder, then rename).
void write_text_file_atomic(const std::string& path, const std::string& text);

}  // namespace segtransfer
