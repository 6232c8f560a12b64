#pragma once
// Class lists: one class name per line, optionally followed by a tab and an integer id.

#include <string>
#include <vector>

namespace utto::io {

struct ClassList {
    std::vector<std::string> names;
    std::vector<int> ids;  ///< the given ids, or 0..C-1 when the file gives none
};

/// Reads a class list. Blank lines and lines starting with '#' are skipped. Either every line has
/// an id or none does; ids must be unique. Throws FileError on an empty list or a malformed line.
ClassList ReadClassList(const std::string& path);

/// Parses class-list text; `source` names it in error messages.
ClassList ParseClassList(const std::string& text, const std::string& source);

}  // namespace utto::io
