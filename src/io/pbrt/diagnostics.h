// Where the pbrt reader says what it could not honour: warnings "file:line:col: ..." appended
// to the caller's list (as the JSON parser's), or errors under --strict.
#pragma once

#include <string>
#include <vector>

#include "core/error.h"

namespace pm::pbrt {

class Diagnostics {
  public:
    Diagnostics(std::vector<std::string>* warnings, bool strict)
        : warnings_(warnings), strict_(strict) {}

    /// Something the file asks for is not rendered at all (an unsupported directive, shape,
    /// parameter): a warning, or an Error under --strict.
    void ignored(const FileLoc& loc, const std::string& what) const {
        if (strict_) throw Error(loc, what + " (an error under --strict)");
        warn(loc, what);
    }
    /// Rendered, but only approximately (a rough conductor as glossy, a texture as its
    /// average): always a warning.
    void approximated(const FileLoc& loc, const std::string& what) const { warn(loc, what); }

  private:
    void warn(const FileLoc& loc, const std::string& what) const {
        if (!warnings_) return;
        std::string where = loc.str();
        warnings_->push_back(where.empty() ? what : where + ": " + what);
    }
    std::vector<std::string>* warnings_;
    bool strict_;
};

}  // namespace pm::pbrt
