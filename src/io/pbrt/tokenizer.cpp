#include "io/pbrt/tokenizer.h"

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace pm::pbrt {

Tokenizer::Tokenizer(std::string text, std::string fileName)
    : text_(std::move(text)), fileName_(std::move(fileName)) {}

char Tokenizer::advance() {
    char c = text_[pos_++];
    if (c == '\n') {
        ++line_;
        column_ = 1;
    } else {
        ++column_;
    }
    return c;
}

std::optional<Token> Tokenizer::next() {
    while (pos_ < text_.size()) {
        char c = text_[pos_];
        if (std::isspace(static_cast<unsigned char>(c))) {
            advance();
        } else if (c == '#') {
            while (pos_ < text_.size() && text_[pos_] != '\n') advance();
        } else if (c == '"') {
            return readString();
        } else if (c == '[' || c == ']') {
            Token t{c == '[' ? TokenKind::LBracket : TokenKind::RBracket, std::string(1, c),
                    here()};
            advance();
            return t;
        } else {
            Token t{TokenKind::Word, {}, here()};
            while (pos_ < text_.size()) {
                char d = text_[pos_];
                if (std::isspace(static_cast<unsigned char>(d)) || d == '"' || d == '[' ||
                    d == ']' || d == '#')
                    break;
                t.text.push_back(advance());
            }
            return t;
        }
    }
    return std::nullopt;
}

Token Tokenizer::readString() {
    Token t{TokenKind::String, {}, here()};
    advance();  // the opening quote
    while (true) {
        if (pos_ >= text_.size()) throw Error(t.loc, "unterminated string");
        FileLoc at = here();
        char c = advance();
        if (c == '"') return t;
        if (c == '\n') throw Error(t.loc, "unterminated string (a newline inside the quotes)");
        if (c != '\\') {
            t.text.push_back(c);
            continue;
        }
        if (pos_ >= text_.size()) throw Error(t.loc, "unterminated string");
        char e = advance();
        switch (e) {
            case 'b':
                t.text.push_back('\b');
                break;
            case 'f':
                t.text.push_back('\f');
                break;
            case 'n':
                t.text.push_back('\n');
                break;
            case 'r':
                t.text.push_back('\r');
                break;
            case 't':
                t.text.push_back('\t');
                break;
            case '\\':
                t.text.push_back('\\');
                break;
            case '\'':
                t.text.push_back('\'');
                break;
            case '"':
                t.text.push_back('"');
                break;
            default:
                throw Error(at, std::string("unknown escape '\\") + e + "' in a string");
        }
    }
}

std::string readSceneText(const std::string& path, const FileLoc& where) {
    // A directory opens as a stream that reads nothing (an empty file), and an Include of
    // /dev/zero or a pipe would read forever: only regular files, as the mesh readers.
    std::error_code ec;
    if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
        throw Error(where, "cannot open '" + path + "': not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        std::string why = std::strerror(errno);
        throw Error(where, "cannot open '" + path + "': " + why);
    }
    std::ostringstream s;
    s << in.rdbuf();
    if (in.bad()) throw Error(where, "cannot read '" + path + "'");
    return s.str();
}

}  // namespace pm::pbrt
