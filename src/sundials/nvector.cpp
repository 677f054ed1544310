// Serial N_Vector construction (owning and view) and element access through the generic API,
// not the NV_*_S macros, which are C casts.
#include "aerohopf/sundials/nvector.hpp"

#include <nvector/nvector_manyvector.h>

#include "aerohopf/core/error.hpp"

namespace aerohopf::sundials {

NVectorPtr make_serial(Context& ctx, index n) {
  NVectorPtr v(N_VNew_Serial(n, ctx));
  if (!v) fail("N_VNew_Serial failed for length {}", n);
  N_VConst(0.0, v.get());
  return v;
}

NVectorPtr make_view(Context& ctx, double* data, index n) {
  NVectorPtr v(N_VMake_Serial(n, data, ctx));
  if (!v) fail("N_VMake_Serial failed for length {}", n);
  return v;
}

ManyVectorView make_many_view(Context& ctx, double* data, const std::vector<index>& part_sizes) {
  ManyVectorView m;
  std::vector<N_Vector> raw;
  for (const index n : part_sizes) {
    m.parts.push_back(make_view(ctx, data, n));
    raw.push_back(m.parts.back().get());
    data += n;
  }
  m.many.reset(N_VNew_ManyVector(static_cast<sunindextype>(raw.size()), raw.data(), ctx));
  if (!m.many) fail("N_VNew_ManyVector failed for {} parts", raw.size());
  return m;
}

double* part_data(N_Vector v, int k) {
  if (N_VGetVectorID(v) == SUNDIALS_NVEC_MANYVECTOR) return N_VGetSubvectorArrayPointer_ManyVector(v, k);
  if (k != 0) fail("part {} requested of a vector that is not a ManyVector", k);
  return N_VGetArrayPointer(v);
}

double* data(N_Vector v) { return N_VGetArrayPointer(v); }

index length(N_Vector v) { return N_VGetLength(v); }

}  // namespace aerohopf::sundials
