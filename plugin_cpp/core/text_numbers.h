// Whitespace-separated numbers of a text block, the inner loop of the package's strict text
// readers (meshfilters.mesh_files: OBJ, PLY ascii, OFF, STL ascii, XYZ). numpy's text conversion
// was most of their time (2x pymeshlab's loader on the dragon's OBJ); this is std::from_chars.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace mf {

/// Every token of text[0, size) between ASCII whitespace (9-13, 32) as a double, correctly
/// rounded (as numpy's and strtod's: a leading '+', "nan", "inf", "infinity"; out-of-range
/// values become +-inf or +-0). Returns false, `out` unspecified, when a token is not a number
/// (hexadecimal, "1,5", "1.5.3", a keyword); then *bad (if given) is the token's offset.
bool parse_doubles(const char* text, std::size_t size, std::vector<double>& out, std::size_t* bad = nullptr);

/// The same for decimal integers (a leading '+' or '-'); false also for a value outside int64.
bool parse_int64s(const char* text, std::size_t size, std::vector<std::int64_t>& out, std::size_t* bad = nullptr);

}  // namespace mf
