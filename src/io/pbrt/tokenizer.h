// pbrt-v4 scene text -> tokens, each with the file:line:column it starts at. Include and
// Import are the parser's business (pbrt_scene.cpp): it opens one Tokenizer per file.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "core/error.h"

namespace pm::pbrt {

enum class TokenKind {
    Word,      ///< a directive or a bare value: WorldBegin, 1.5, -2e3, true
    String,    ///< "quoted", escapes resolved
    LBracket,  ///< [
    RBracket,  ///< ]
};

struct Token {
    TokenKind kind = TokenKind::Word;
    std::string text;  ///< the word, or the string without quotes and with escapes resolved
    FileLoc loc;
};

class Tokenizer {
  public:
    /// `fileName` names the text in every location.
    Tokenizer(std::string text, std::string fileName);

    /// The next token, or nullopt at the end of the text. Comments (# to end of line) are
    /// skipped. Throws pm::Error at the place of an unterminated string, a newline inside a
    /// string or an unknown escape.
    std::optional<Token> next();

    const std::string& fileName() const { return fileName_; }

  private:
    FileLoc here() const { return {fileName_, line_, column_}; }
    char advance();
    Token readString();

    std::string text_, fileName_;
    size_t pos_ = 0;
    int line_ = 1, column_ = 1;
};

/// Where a file named in the scene (Include, PLY, image) is: relative to the including file,
/// else to the main file's directory (where pbrt-v4 looks).
using PathResolver = std::function<std::filesystem::path(const std::string&)>;

/// The file's text; throws pm::Error naming `where` (the Include's place) if it cannot be read.
std::string readSceneText(const std::string& path, const FileLoc& where);

}  // namespace pm::pbrt
