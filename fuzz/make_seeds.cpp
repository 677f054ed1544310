// Writes the Plot3D and boundary-file seeds of fuzz/corpus/ from seed_slab() (the same grid that
// fuzz_boundary_file reads into), with the library's own writers:
//   cmake --build build/fuzz --target fuzz_make_seeds && build/fuzz/fuzz/fuzz_make_seeds fuzz/corpus
// Plot3D: the grid in ASCII, Fortran records and C stream, and in single-precision Fortran
// records (which the reader accepts; write_plot3d writes double only). Boundary file: the grid's
// own. (fuzz/corpus/fuzz_boundary_file/slab_inline.bc.toml is the same file spelled by hand with
// inline tables, and a block left without patches.)
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "aerohopf/grid/boundary_file.hpp"
#include "aerohopf/grid/plot3d.hpp"
#include "fuzz_common.hpp"

namespace {

void put_record(std::ofstream& out, const std::string& payload) {
  const auto n = static_cast<std::int32_t>(payload.size());
  out.write(reinterpret_cast<const char*>(&n), 4);
  out.write(payload.data(), static_cast<std::streamsize>(payload.size()));
  out.write(reinterpret_cast<const char*>(&n), 4);
}

template <class T>
void append(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

void write_single_precision(const std::string& path, const aerohopf::grid::MultiBlockGrid& g) {
  std::ofstream out(path, std::ios::binary);
  std::string r;
  append(r, static_cast<std::int32_t>(g.blocks.size()));
  put_record(out, r);
  r.clear();
  for (const auto& b : g.blocks)
    for (int d = 0; d < 3; ++d) append(r, static_cast<std::int32_t>(b.n_points()[d]));
  put_record(out, r);
  for (const auto& b : g.blocks) {
    r.clear();
    for (Eigen::Index c = 0; c < 3; ++c)
      for (const auto& p : b.points()) append(r, static_cast<float>(p[c]));
    put_record(out, r);
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace aerohopf::grid;
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR (e.g. fuzz/corpus)\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const MultiBlockGrid g = make_aerofoil_slab(aerohopf::fuzz::seed_slab());
  write_plot3d(dir + "/fuzz_plot3d/slab_ascii.xyz", g, Plot3dFormat::Ascii);
  write_plot3d(dir + "/fuzz_plot3d/slab_binary.xyz", g, Plot3dFormat::FortranBinary);
  write_plot3d(dir + "/fuzz_plot3d/slab_cbinary.xyz", g, Plot3dFormat::CBinary);
  write_single_precision(dir + "/fuzz_plot3d/slab_binary_single.xyz", g);
  write_boundary_file(dir + "/fuzz_boundary_file/slab.bc.toml", g);
  std::printf("wrote %zu blocks to %s/fuzz_plot3d and %s/fuzz_boundary_file\n", g.blocks.size(), dir.c_str(),
              dir.c_str());
  return 0;
}
