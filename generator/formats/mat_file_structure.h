#pragma once
// The element structure of a MATLAB 5 MAT-file (the NYU layout's joint_data.mat, docs/formats.md):
// a 128-byte header, then top-level data elements of an 8-byte tag (type, byte count) and their
// bytes. matio trusts what a file claims: it reads a variable cut short by truncation without an
// error (the missing values come out stale or denormal) and allocates what an array's dimensions
// claim while it lists the variables (a 4.6 KB cell array made it calloc 11 GB:
// fuzz/findings/README.md). So the NYU reader checks the structure before matio sees the file.
#include <string>

namespace handforge::generator {

// Throws Error("PATH: ...") naming the first fault: a header of another version than MATLAB 5 or
// 7.3 (which matio would read as MAT v4); an element that runs past the end of the file or of its
// enclosing array, or trailing bytes after the last one; an array whose dimensions claim more
// values than its bytes can hold (every cell or struct field takes an 8-byte tag at least, every
// numeric or character value one byte), whose numeric data is not exactly its values' size, or of
// a class matio cannot read. Compressed (miCOMPRESSED) arrays are checked by their header only,
// against deflate's greatest ratio; MAT 7.3 files (HDF5 inside) are left to their library.
void check_mat_structure(const std::string& path);

}  // namespace handforge::generator
