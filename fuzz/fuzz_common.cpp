// Linked into every fuzz target: a failed AEROHOPF_ASSERT (compiled in, the fuzz build does not
// define NDEBUG) aborts, so libFuzzer reports it as a finding. In the library it throws
// aerohopf::Error("internal error: ..."), which the targets would otherwise swallow as an
// expected rejection of bad input; telling the two apart by the message is not possible, since
// messages quote the input. This definition takes the place of the one in libaerohopf_core.a
// (core/error.cpp holds nothing else, so its object is never pulled in; should it ever be, the
// link fails loudly with a duplicate symbol instead of silently losing the check).
#include <cstdio>
#include <cstdlib>

#include "aerohopf/core/error.hpp"

namespace aerohopf::detail {

void assertion_failed(const char* expr, const char* file, int line) {
  std::fprintf(stderr, "aerohopf fuzz: internal assertion '%s' failed at %s:%d\n", expr, file, line);
  std::abort();
}

}  // namespace aerohopf::detail
