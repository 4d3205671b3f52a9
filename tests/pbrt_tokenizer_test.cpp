// The pbrt tokenizer: token kinds, file:line:column of each token, string escapes, comments,
// and errors at the place of the problem.
#include <gtest/gtest.h>

#include <vector>

#include "core/error.h"
#include "expect_error.h"
#include "io/pbrt/tokenizer.h"

namespace pm::pbrt {
namespace {

std::vector<Token> all(const std::string& text) {
    Tokenizer t(text, "s.pbrt");
    std::vector<Token> out;
    while (std::optional<Token> k = t.next()) out.push_back(*k);
    return out;
}

std::string errorOf(const std::string& text) {
    return test::errorMessage([&] { all(text); });
}

TEST(PbrtTokenizer, KindsAndLocations) {
    std::vector<Token> t =
        all("WorldBegin # a comment \"not a string\"\n  Shape \"sphere\" [1 -2.5e1]\n");
    ASSERT_EQ(t.size(), 7u);
    EXPECT_EQ(t[0].kind, TokenKind::Word);
    EXPECT_EQ(t[0].text, "WorldBegin");
    EXPECT_EQ(t[0].loc.str(), "s.pbrt:1:1");
    EXPECT_EQ(t[1].text, "Shape");
    EXPECT_EQ(t[1].loc.str(), "s.pbrt:2:3");
    EXPECT_EQ(t[2].kind, TokenKind::String);
    EXPECT_EQ(t[2].text, "sphere");
    EXPECT_EQ(t[2].loc.str(), "s.pbrt:2:9");
    EXPECT_EQ(t[3].kind, TokenKind::LBracket);
    EXPECT_EQ(t[3].loc.column, 18);
    EXPECT_EQ(t[4].text, "1");
    EXPECT_EQ(t[5].text, "-2.5e1");
    EXPECT_EQ(t[5].loc.column, 21);
    EXPECT_EQ(t[6].kind, TokenKind::RBracket);
}

TEST(PbrtTokenizer, BracketsNeedNoSpaces) {
    std::vector<Token> t = all("[1 2]\"a\"[\"b\"]");
    ASSERT_EQ(t.size(), 8u);
    EXPECT_EQ(t[2].text, "2");
    EXPECT_EQ(t[3].kind, TokenKind::RBracket);
    EXPECT_EQ(t[4].text, "a");
    EXPECT_EQ(t[6].text, "b");
}

TEST(PbrtTokenizer, StringEscapes) {
    std::vector<Token> t = all(R"("a\"b\\c\nd\te" "it's # no comment")");
    ASSERT_EQ(t.size(), 2u);
    EXPECT_EQ(t[0].text, "a\"b\\c\nd\te");
    EXPECT_EQ(t[1].text, "it's # no comment");
}

TEST(PbrtTokenizer, CommentAtEndOfFileWithoutNewline) {
    std::vector<Token> t = all("Identity # done");
    ASSERT_EQ(t.size(), 1u);
}

TEST(PbrtTokenizer, ErrorsNameThePlace) {
    EXPECT_EQ(errorOf("Shape\n  \"sphere"), "s.pbrt:2:3: unterminated string");
    EXPECT_EQ(errorOf("\"abc\ndef\""),
              "s.pbrt:1:1: unterminated string (a newline inside the quotes)");
    EXPECT_EQ(errorOf("x \"a\\qb\""), "s.pbrt:1:5: unknown escape '\\q' in a string");
}

}  // namespace
}  // namespace pm::pbrt
