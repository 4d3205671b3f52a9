// The one error type: a message with the place it refers to (file, line, column).
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace pm {

struct FileLoc {
    std::string file;  ///< empty when the error has no file
    int line = 0;      ///< 1-based; 0 when unknown
    int column = 0;    ///< 1-based; 0 when unknown

    /// "file:line:col", "file:line" or "file", as much as is known.
    std::string str() const {
        std::ostringstream s;
        s << file;
        if (line > 0) s << ':' << line;
        if (line > 0 && column > 0) s << ':' << column;
        return s.str();
    }
};

class Error : public std::runtime_error {
  public:
    Error(FileLoc loc, const std::string& message)
        : std::runtime_error(format(loc, message)), loc_(std::move(loc)), message_(message) {}
    explicit Error(const std::string& message) : Error(FileLoc{}, message) {}

    const FileLoc& loc() const { return loc_; }
    /// The message without the place.
    const std::string& message() const { return message_; }

  private:
    static std::string format(const FileLoc& loc, const std::string& message) {
        std::string where = loc.str();
        return where.empty() ? message : where + ": " + message;
    }
    FileLoc loc_;
    std::string message_;
};

}  // namespace pm
