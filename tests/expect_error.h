// Asserting that a call throws pm::Error with given parts in its message, or reading its text.
#pragma once

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>

#include "core/error.h"

namespace pm::test {

/// Runs `fn`, expecting a pm::Error whose text contains every one of `parts`.
template <typename Fn>
void expectError(Fn fn, std::initializer_list<std::string> parts) {
    try {
        fn();
        ADD_FAILURE() << "no error thrown";
    } catch (const Error& e) {
        for (const std::string& part : parts)
            EXPECT_NE(std::string(e.what()).find(part), std::string::npos)
                << "'" << part << "' not in: " << e.what();
    }
}

/// The text of the pm::Error that `fn` throws, or "" when it throws none.
template <typename Fn>
std::string errorMessage(Fn fn) {
    try {
        fn();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace pm::test
