#pragma once
// The convective numerical flux behind one interface: the flux type is chosen once, at setup,
// by name, and the face loop calls numerical_flux, a switch that inlines the chosen kernel
// (no virtual call per face). Kernels are templates on the scalar (double or Dual<N>).
#include <string>
#include <vector>

#include "aerohopf/flow/gas.hpp"
#include "aerohopf/flow/osher_flux.hpp"
#include "aerohopf/flow/roe_flux.hpp"

namespace aerohopf::flow {

enum class FluxType { Osher, Roe, RoeSmooth };

/// "osher" -> Osher, "roe" -> Roe, "roe-smooth" -> RoeSmooth; anything else throws
/// aerohopf::Error listing the names.
FluxType parse_flux(const std::string& name);

/// The name parse_flux accepts for t.
const char* flux_name(FluxType t);

/// Every name parse_flux accepts, in the registry's order (for a case file's choice list).
std::vector<std::string> flux_names();

/// F(UL, UR; S, q) of the chosen type; F(U, U) = physical_flux(U, f) for every type.
/// entropy_fix: the Roe fluxes' delta (FlowOptions::entropy_fix; Osher has none).
template <class T, class G>
Cons<T> numerical_flux(FluxType type, const Cons<T>& UL, const Cons<T>& UR, const FaceGeomT<G>& f,
                       double entropy_fix = 0.1) {
  switch (type) {
    case FluxType::Roe:
      return roe_flux(UL, UR, f, entropy_fix);
    case FluxType::RoeSmooth:
      return roe_flux(UL, UR, f, entropy_fix, true);
    case FluxType::Osher:
      break;
  }
  return osher_flux(UL, UR, f);
}

}  // namespace aerohopf::flow
