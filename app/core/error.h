// The base of every error plab throws for something a user can act on, in every layer: whether it
// is bad input (a file, value or option is wrong) or a failure of the machine (no GL context, a
// full disk), and whether its message already names what it is about ("p.json: /technique/name:
// ...") or needs the program's name before it ("plab: --pixel 3,x: ..."). The command line maps
// the kind to its exit code in one place (app/cli/main.cpp). Pure (std only).
#pragma once

#include <stdexcept>
#include <string>

namespace plab {

enum class ErrorKind { BadInput, Failure };

struct Error : std::runtime_error {
    Error(const std::string& what, ErrorKind k, bool names) : std::runtime_error(what), kind(k), namesItsSubject(names) {}
    ErrorKind kind;
    bool namesItsSubject;  // the message starts with its file or option; printed as it is
};

// One error type per source, each with its kind and naming fixed.
template <ErrorKind K, bool NamesItsSubject>
struct ErrorOf : Error {
    explicit ErrorOf(const std::string& what) : Error(what, K, NamesItsSubject) {}
    explicit ErrorOf(const char* what) : Error(what, K, NamesItsSubject) {}
};

}  // namespace plab
