#pragma once
// Serial N_Vectors with unique ownership: owning vectors for SUNDIALS work space and views over
// aerohopf's own contiguous arrays, so state and residual data are never copied in or out.
#include <nvector/nvector_serial.h>
#include <sundials/sundials_nvector.h>

#include <memory>
#include <type_traits>
#include <vector>

#include "aerohopf/sundials/context.hpp"

namespace aerohopf::sundials {

struct NVectorDeleter {
  void operator()(N_Vector v) const noexcept { N_VDestroy(v); }
};
using NVectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorDeleter>;

/// An owning serial vector of length n, zeroed. Throws aerohopf::Error if SUNDIALS fails.
NVectorPtr make_serial(Context& ctx, index n);
/// A serial vector over the caller's data[0, n) (no copy; data must outlive the vector and may
/// be null, to be attached later with N_VSetArrayPointer).
NVectorPtr make_view(Context& ctx, double* data, index n);
/// A ManyVector over consecutive pieces of the caller's array (e.g. the flow and structure
/// parts of a coupled state), with the serial views it is made of. The ManyVector does not own
/// its parts, so they live here too. Clones SUNDIALS makes of it have separate storage per part.
struct ManyVectorView {
  std::vector<NVectorPtr> parts;
  NVectorPtr many;
  N_Vector get() const { return many.get(); }
};
ManyVectorView make_many_view(Context& ctx, double* data, const std::vector<index>& part_sizes);
/// Data of part k of a ManyVector (or of the whole vector, k = 0, for a serial one).
double* part_data(N_Vector v, int k);

/// The data array of a serial vector.
double* data(N_Vector v);
/// The global length of a vector.
index length(N_Vector v);

}  // namespace aerohopf::sundials
