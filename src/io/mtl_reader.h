#pragma once
// Wavefront MTL reader: the few statements of a material library that a glTF material can
// carry. Read: `newmtl name`, `Kd r [g b]` (g and b default to r), `d [-halo] factor`,
// `Tr factor` (dissolve 1 - Tr, used only when the material has no `d`), and
// `map_Kd [options] file` (options such as -s, -o, -t, -mm, -bm, -clamp are skipped; the file
// name may hold spaces, a backslash is taken for a folder separator). Every other statement,
// `Kd spectral|xyz` and statements before the first `newmtl` are ignored, the last two with a
// warning. Values are kept as the file gives them (not clamped to [0, 1]).
//
// A malformed or non-finite number, or a `newmtl` without a name, is an InputError naming
// the .mtl file and "line N".
#include <istream>
#include <string>
#include <vector>

#include "io/polygon_soup.h"

namespace fdtess {

struct MtlLibrary {
  std::vector<SoupMaterial> materials;  // in order of `newmtl`; a name defined again keeps
                                        // its first definition (and gets a warning)
  std::vector<std::string> warnings;    // "FILE:line N: text", for the CLI to print
};

// Reads a material library from `in` to its end. `path` names the file in messages, and
// map_Kd names are resolved relative to its folder (an absolute map_Kd name is kept).
MtlLibrary read_mtl(std::istream& in, const std::string& path);

}  // namespace fdtess
