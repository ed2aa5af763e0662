#pragma once
// The element structure of a MATLAB 5 MAT-file (the NYU layout's joint_data.mat, docs/formats.md):
// a 128-byte header, then top-level data elements of an 8-byte tag (type, byte count) and their
// bytes. matio reads a variable cut short by truncation without an error (the missing values come
// out stale or denormal), so the NYU reader checks, before it reads any variable, that every
// element lies wholly inside the file and that they end exactly at its end.
#include <string>

namespace handforge::generator {

// Throws Error("PATH: ...") naming the first element that runs past the end of the file (or
// trailing bytes after the last one), or a header of another version than MATLAB 5 or 7.3 (which
// matio would read as MAT v4). MAT 7.3 files (HDF5 inside) are left to matio.
void check_mat_structure(const std::string& path);

}  // namespace handforge::generator
