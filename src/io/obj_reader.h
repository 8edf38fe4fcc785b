#pragma once
// Wavefront OBJ reader: a streaming line parser for polygonal OBJ with OpenSubdiv's `t` tags.
//
// Read: `v x y z [w | r g b ...]` (extra numbers ignored), `vt u [v [w]]` (v defaults to 0,
// w ignored), `vn` (checked, then ignored), `f` with indices v, v/vt, v//vn or v/vt/vn,
// 1-based or negative (relative to the elements read so far), faces of 3 or more corners.
// Tags (`t name nint/nfloat/nstring ints floats strings`, indices 0-based, the convention of
// OpenSubdiv's regression/common/far_utils.h): crease, corner, hole, interpolateboundary,
// creasemethod; other tags are ignored with a warning. Materials: `mtllib` files (relative to
// the OBJ's folder, or to the current folder for standard input) are read with read_mtl as
// they are named, a missing one is a warning, and so is one outside the OBJ's folder (or not a
// regular file), which is not read unless external paths are allowed, as for glTF buffers; `usemtl` sets face_material (see
// PolygonSoup), a name no mtllib defines is a warning. Accepted and ignored: o, g, s, l, p, vp
// and display attributes. Comments, CRLF/CR line ends, tabs, a UTF-8 byte order mark and `\`
// line continuation are understood.
//
// The input is strict where a wrong guess would change the surface: a malformed number,
// a missing or out-of-range index, a face that repeats a vertex, texture coordinates on only
// some faces, free-form geometry, a binary or UTF-16 file are InputErrors naming "line N".
#include <istream>
#include <string>

#include "io/polygon_soup.h"

namespace fdtess {

struct ObjOptions {
  // Read mtllib files outside the OBJ's folder too (absolute paths, "..").
  bool allow_external_paths = false;
};

// Reads an OBJ from `in` to its end, streaming (memory grows with the mesh, not the file).
// `source_name` names the input in messages and in the result's `source` ("-" for standard
// input). Throws InputError for malformed input (of the OBJ or of a .mtl file it names) or
// when there are no faces.
PolygonSoup read_obj(std::istream& in, const std::string& source_name,
                     const ObjOptions& options = {});

// Opens `path` and reads it as OBJ; throws InputError("cannot open: ...") if it cannot be read.
PolygonSoup read_obj_file(const std::string& path, const ObjOptions& options = {});

}  // namespace fdtess
