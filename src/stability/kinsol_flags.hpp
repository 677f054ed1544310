#pragma once
// Internal: what a KINSOL return flag means, for newton_krylov's messages.

namespace aerohopf::stability::detail {

/// A sentence on why KINSOL stopped with `flag`, or "" for the flags without one.
const char* kinsol_flag_meaning(int flag);

}  // namespace aerohopf::stability::detail
