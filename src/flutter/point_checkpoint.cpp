#include "aerohopf/flutter/point_checkpoint.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "aerohopf/core/atomic_file.hpp"
#include "aerohopf/core/error.hpp"
#include "aerohopf/core/input_file.hpp"
#include "aerohopf/flutter/trace_checkpoint.hpp"

namespace aerohopf::flutter {

namespace {

double finite_number(const nlohmann::json& j, const char* key, const std::string& path, const char* where) {
  if (!j.contains(key) || !j[key].is_number() || !std::isfinite(j[key].get<double>()))
    fail("{}: the hopf checkpoint's {} has no finite number '{}'", path, where, key);
  return j[key].get<double>();
}

}  // namespace

void PointCheckpoint::read_steady(const nlohmann::json& s, const std::string& path, std::size_t n_flow) {
  if (!s.is_object() || !s.contains("converged") || !s["converged"].is_boolean())
    fail("{}: the hopf checkpoint's 'steady' must be an object with a true/false 'converged'", path);
  steady_.converged = s["converged"].get<bool>();
  steady_.cfl = finite_number(s, "cfl", path, "steady solve");
  steady_.residual0 = finite_number(s, "residual0", path, "steady solve");
  steady_.elapsed_s = finite_number(s, "elapsed_s", path, "steady solve");
  const double order = finite_number(s, "order", path, "steady solve");
  if (order != 1.0 && order != 2.0) fail("{}: the hopf checkpoint's steady order is {}, not 1 or 2", path, order);
  steady_.order = static_cast<int>(order);
  if (!(steady_.cfl > 0.0) || !(steady_.residual0 > 0.0))
    fail("{}: the hopf checkpoint's steady CFL and initial residual must be positive", path);
  const std::string state = dir_ + "/steady.bin";
  const std::uintmax_t bytes = check_input_file(state, "hopf checkpoint state", kMaxGridInputBytes);
  if (bytes != n_flow * sizeof(double))
    fail("{}: the hopf checkpoint's steady flow has {} bytes; this grid's flow needs {}", state, bytes,
         n_flow * sizeof(double));
  std::ifstream in(state, std::ios::binary);
  steady_.wf.resize(n_flow);
  read_finite(in, steady_.wf.data(), n_flow, state, "steady flow");
}

void PointCheckpoint::read_start(const nlohmann::json& st, const std::string& path, std::size_t n_flow) {
  if (!st.is_object() || !st.contains("info") || !st["info"].is_object())
    fail("{}: the hopf checkpoint's 'start' must be an object with an object 'info'", path);
  start_.mu = finite_number(st, "mu", path, "start");
  start_.omega = finite_number(st, "omega", path, "start");
  const double size = finite_number(st, "size", path, "start");
  if (!(start_.omega > 0.0) || size < static_cast<double>(n_flow) || size > static_cast<double>(n_flow) + 1e6 ||
      size != std::floor(size))
    fail("{}: the hopf checkpoint's start has omega {} and {} unknowns (the flow alone has {})", path, start_.omega,
         size, n_flow);
  const std::string state = dir_ + "/start.bin";
  const std::size_t n = static_cast<std::size_t>(size);
  const std::uintmax_t bytes = check_input_file(state, "hopf checkpoint start", kMaxGridInputBytes);
  if (bytes != 3 * n * sizeof(double))
    fail("{}: the hopf checkpoint's start has {} bytes; {} unknowns need {}", state, bytes, n, 3 * n * sizeof(double));
  std::ifstream in(state, std::ios::binary);
  for (auto* v : {&start_.P1, &start_.P2, &start_.q}) {
    v->resize(n);
    read_finite(in, v->data(), n, state, "start vector");
  }
  start_info_ = st["info"];
  start_size_ = n;
}

void PointCheckpoint::read_transfer(const nlohmann::json& t, const std::string& path) {
  if (!t.is_array()) fail("{}: the hopf checkpoint's 'transfer' must be an array", path);
  for (std::size_t e = 0; e < t.size(); ++e) {
    const nlohmann::json& h = t[e];
    const std::string where = fmt::format("transfer entry {}", e + 1);
    if (!h.is_object()) fail("{}: the hopf checkpoint's {} is not an object", path, where);
    const double omega = finite_number(h, "omega", path, where.c_str());
    const double rows = finite_number(h, "rows", path, where.c_str()),
                 cols = finite_number(h, "cols", path, where.c_str());
    if (!(omega > 0.0) || rows < 1 || cols < 1 || rows > 1000 || cols > 1000 || rows != std::floor(rows) ||
        cols != std::floor(cols))
      fail("{}: the hopf checkpoint's {} has omega {} and a {} x {} matrix", path, where, omega, rows, cols);
    const std::size_t size = static_cast<std::size_t>(rows * cols);
    for (const char* part : {"re", "im"})
      if (!h.contains(part) || !h[part].is_array() || h[part].size() != size)
        fail("{}: the hopf checkpoint's {} needs '{}' with {} numbers", path, where, part, size);
    Eigen::MatrixXcd H(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    for (std::size_t i = 0; i < size; ++i) {
      const nlohmann::json &re = h["re"][i], &im = h["im"][i];
      if (!re.is_number() || !im.is_number() || !std::isfinite(re.get<double>()) || !std::isfinite(im.get<double>()))
        fail("{}: the hopf checkpoint's {} has a non-finite entry ({})", path, where, i + 1);
      H(static_cast<Eigen::Index>(i) / H.cols(), static_cast<Eigen::Index>(i) % H.cols()) = {re.get<double>(),
                                                                                             im.get<double>()};
    }
    transfer_[omega] = H;
  }
}

PointCheckpoint::PointCheckpoint(const std::string& dir, nlohmann::json identity, bool resume, std::size_t n_flow)
    : dir_(dir + "/checkpoint"), identity_(std::move(identity)) {
  const std::string path = dir_ + "/point.json";
  if (!resume || !std::filesystem::exists(path)) return;
  const std::string text = read_input_file(path, "hopf checkpoint");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    fail(
        "{}: the hopf checkpoint is not valid JSON: it is corrupt or was cut short; run without --resume to start "
        "again",
        path);
  }
  if (!j.is_object() || !j.contains("problem"))
    fail("{}: the hopf checkpoint does not say which problem it is of", path);
  const std::string diff = identity_difference(j["problem"], identity_);
  if (!diff.empty())
    fail("{}: the checkpoint is of another problem: {}; run without --resume to start again, or use another --out",
         path, diff);
  if (j.contains("steady")) read_steady(j["steady"], path, n_flow);
  if (j.contains("start")) read_start(j["start"], path, n_flow);
  if (j.contains("transfer")) read_transfer(j["transfer"], path);
}

void PointCheckpoint::save_steady(const std::vector<double>& wf, bool converged, int order, double cfl,
                                  double residual0, double elapsed_s) {
  if (!on()) return;
  make_directories(dir_);
  write_file_atomically(
      dir_ + "/steady.bin",
      [&](std::ostream& o) {
        o.write(reinterpret_cast<const char*>(wf.data()), static_cast<std::streamsize>(wf.size() * sizeof(double)));
      },
      true);
  steady_ = {{}, converged, order, cfl, residual0, elapsed_s};
  write_head();
}

coupling::TransferStore PointCheckpoint::transfer_store() {
  coupling::TransferStore s;
  if (!on()) return s;
  s.lookup = [this](double omega, Eigen::MatrixXcd& H) {
    const auto it = transfer_.find(omega);
    if (it == transfer_.end()) return false;
    H = it->second;
    ++reused_;
    return true;
  };
  s.store = [this](double omega, const Eigen::MatrixXcd& H) {
    transfer_[omega] = H;
    write_head();
  };
  return s;
}

void PointCheckpoint::save_start(const stability::HopfGuess& g, const nlohmann::json& info) {
  if (!on() || g.P1.empty() || g.P2.size() != g.P1.size() || g.q.size() != g.P1.size()) return;
  make_directories(dir_);
  write_file_atomically(
      dir_ + "/start.bin",
      [&](std::ostream& o) {
        for (const auto* v : {&g.P1, &g.P2, &g.q})
          o.write(reinterpret_cast<const char*>(v->data()), static_cast<std::streamsize>(v->size() * sizeof(double)));
      },
      true);
  start_ = {};  // the vectors are in the file: no copy is held through the Hopf solve
  start_.mu = g.mu;
  start_.omega = g.omega;
  start_size_ = g.P1.size();
  start_info_ = info;
  write_head();
}

stability::HopfGuess PointCheckpoint::take_start(std::vector<double> w0, nlohmann::json& info) {
  AEROHOPF_CHECK(start_.P1.size() == start_size_, "the hopf checkpoint's start was handed over already");
  stability::HopfGuess g = std::move(start_);
  start_ = {};
  start_.mu = g.mu;
  start_.omega = g.omega;
  g.w = std::move(w0);
  info = start_info_;
  return g;
}

void PointCheckpoint::write_head() const {
  nlohmann::json j{{"problem", identity_}};
  if (steady_.residual0 > 0.0)
    j["steady"] = {{"converged", steady_.converged}, {"order", steady_.order},         {"cfl", steady_.cfl},
                   {"residual0", steady_.residual0}, {"elapsed_s", steady_.elapsed_s}, {"state", "steady.bin"}};
  nlohmann::json t = nlohmann::json::array();
  for (const auto& [omega, H] : transfer_) {
    nlohmann::json re = nlohmann::json::array(), im = nlohmann::json::array();
    for (Eigen::Index r = 0; r < H.rows(); ++r)
      for (Eigen::Index c = 0; c < H.cols(); ++c) {
        re.push_back(H(r, c).real());
        im.push_back(H(r, c).imag());
      }
    t.push_back({{"omega", omega}, {"rows", H.rows()}, {"cols", H.cols()}, {"re", re}, {"im", im}});
  }
  j["transfer"] = t;
  if (has_start())
    j["start"] = {{"mu", start_.mu},
                  {"omega", start_.omega},
                  {"size", start_size_},
                  {"info", start_info_},
                  {"state", "start.bin"}};
  make_directories(dir_);
  write_text_atomically(dir_ + "/point.json", j.dump(1));
}

}  // namespace aerohopf::flutter
