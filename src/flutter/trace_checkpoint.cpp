#include "aerohopf/flutter/trace_checkpoint.hpp"

#include <cmath>
#include <fstream>
#include <set>

#include "aerohopf/core/digest.hpp"
#include "aerohopf/core/error.hpp"
#include "aerohopf/core/input_file.hpp"

namespace aerohopf::flutter {

namespace {

/// Keys that change where a trace stops, or its threads, but none of its points.
const std::set<std::string>& keys_outside_identity() {
  static const std::set<std::string> keys{"case.title",       "trace.max_points",      "trace.mach_end",
                                          "trace.flow_ahead", "hopf.transfer_threads", "hopf.checkpoint_interval_s"};
  return keys;
}

std::string grid_digest(const grid::MultiBlockGrid& g) {
  Digest d;
  d.add(g.reference_length_m);
  for (const auto& b : g.blocks) {
    for (int k = 0; k < 3; ++k) d.add(static_cast<long long>(b.n_points()[k]));
    d.add(b.points().data(), b.points().size() * sizeof(grid::Vec3));
    for (const auto& p : b.patches()) {
      d.add(static_cast<long long>(p.type));
      d.add(static_cast<long long>(p.donor_block));
      for (int k = 0; k < 3; ++k)
        for (int v :
             {p.range.begin[k], p.range.end[k], p.donor_range.begin[k], p.donor_range.end[k], p.transform.code()[k]})
          d.add(static_cast<long long>(v));
    }
  }
  return d.hex();
}

bool finite_numbers(const nlohmann::json& j) {
  if (j.is_number()) return std::isfinite(j.get<double>());
  if (j.is_object() || j.is_array()) {
    for (const auto& e : j)
      if (!finite_numbers(e)) return false;
    return true;
  }
  return j.is_string() || j.is_boolean();
}

}  // namespace

nlohmann::json problem_identity(const CaseFile& cf, const grid::MultiBlockGrid& g, const std::string& mode_file) {
  nlohmann::json keys = nlohmann::json::object();
  for (const auto& [k, v] : cf.flattened())
    if (keys_outside_identity().count(k) == 0) keys[k] = v;
  return {{"case", keys},
          {"grid", grid_digest(g)},
          {"modes", mode_file.empty() ? std::string() : Digest().add(read_input_file(mode_file, "mode file")).hex()}};
}

std::string identity_difference(const nlohmann::json& stored, const nlohmann::json& identity) {
  if (!stored.is_object() || !stored.contains("case") || !stored["case"].is_object())
    return "it holds no problem identity";
  const auto& a = stored["case"];
  const auto& b = identity.at("case");
  std::set<std::string> keys;
  for (const auto& [k, v] : a.items()) keys.insert(k);
  for (const auto& [k, v] : b.items()) keys.insert(k);
  const auto text = [](const nlohmann::json& j, const std::string& k) {
    return j.contains(k) && j[k].is_string() ? j[k].get<std::string>() : std::string("(not set)");
  };
  for (const auto& k : keys)
    if (text(a, k) != text(b, k))
      return fmt::format("{} is {} in the checkpoint and {} in this case", k, text(a, k), text(b, k));
  for (const char* part : {"grid", "modes"})
    if (stored.value(part, std::string("?")) != identity.at(part).get<std::string>())
      return fmt::format("the {} differs (digest {} in the checkpoint, {} now)",
                         part == std::string("grid") ? "grid" : "mode file", stored.value(part, std::string("?")),
                         identity.at(part).get<std::string>());
  return "";
}

nlohmann::json read_checkpoint_head(const std::string& path, const nlohmann::json& identity,
                                    const std::vector<std::string>& numbers, const std::vector<std::string>& counts) {
  const std::string text = read_input_file(path, "trace checkpoint");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    fail(
        "{}: the trace checkpoint is not valid JSON ({}): it is corrupt or was cut short; run without --resume to "
        "start the trace again",
        path, text.empty() ? "the file is empty" : fmt::format("{} bytes", text.size()));
  }
  if (!j.is_object()) fail("{}: the trace checkpoint is not a JSON object", path);
  if (!j.contains("problem"))
    fail(
        "{}: the checkpoint does not say which problem it belongs to (an older aerohopf wrote it); run without "
        "--resume to start the trace again",
        path);
  const std::string diff = identity_difference(j.value("problem", nlohmann::json()), identity);
  if (!diff.empty())
    fail(
        "{}: the checkpoint is of another problem: {}; run without --resume to start a new trace, or use another "
        "--out",
        path, diff);
  const auto require = [&](const char* key) -> const nlohmann::json& {
    if (!j.contains(key)) fail("{}: the trace checkpoint has no '{}'", path, key);
    return j[key];
  };
  const nlohmann::json& rows = require("rows");
  if (!rows.is_array() || rows.empty()) fail("{}: the checkpoint's 'rows' must be a non-empty array", path);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].is_object() || !finite_numbers(rows[i]))
      fail("{}: the checkpoint's row {} is not an object of finite numbers", path, i + 1);
    if (!rows[i].contains("mach") || !rows[i]["mach"].is_number())
      fail("{}: the checkpoint's row {} has no number 'mach'", path, i + 1);
    for (const char* k : {"newton_steps", "linear_iterations"})
      if (!rows[i].contains(k) || !rows[i][k].is_number_integer() || rows[i][k].get<long long>() < 0)
        fail("{}: the checkpoint's row {} has no whole number '{}'", path, i + 1, k);
  }
  const nlohmann::json& state = require("state");
  const std::string expected = fmt::format("state_{}.bin", rows.size());
  if (!state.is_string() || state.get<std::string>() != expected)
    fail("{}: the checkpoint's 'state' must be \"{}\" (its {} rows)", path, expected, rows.size());
  for (const auto& k : numbers) {
    const nlohmann::json& v = require(k.c_str());
    if (!finite_numbers(v) || !(v.is_number() || v.is_array()))
      fail("{}: the checkpoint's '{}' must be finite numbers", path, k);
  }
  for (const auto& k : counts) {
    const nlohmann::json& v = require(k.c_str());
    if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<long long>() > 1000000)
      fail("{}: the checkpoint's '{}' must be a whole number from 0 to 1000000", path, k);
  }
  return j;
}

void read_finite(std::istream& in, double* v, std::size_t n, const std::string& path, const char* what) {
  in.read(reinterpret_cast<char*>(v), static_cast<std::streamsize>(n * sizeof(double)));
  if (!in) fail("{}: the trace checkpoint is truncated (in {})", path, what);
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i]))
      fail("{}: the trace checkpoint's {} holds a non-finite value (entry {})", path, what, i + 1);
}

void write_branch_point(std::ostream& o, const stability::HopfBranchPoint& pt) {
  const double head[12] = {pt.lambda,
                           pt.mu,
                           pt.omega,
                           static_cast<double>(pt.newton_steps),
                           static_cast<double>(pt.linear_iterations),
                           pt.ds,
                           pt.ds_next,
                           static_cast<double>(pt.cuts),
                           pt.fold ? 1.0 : 0.0,
                           pt.landed ? 1.0 : 0.0,
                           pt.wall_s,
                           static_cast<double>(pt.w.size())};
  o.write(reinterpret_cast<const char*>(head), sizeof head);
  for (const auto* v : {&pt.w, &pt.P1, &pt.P2})
    o.write(reinterpret_cast<const char*>(v->data()), static_cast<std::streamsize>(v->size() * sizeof(double)));
}

stability::HopfBranchPoint read_branch_point(std::istream& in, std::size_t n, const std::string& path) {
  double head[12];
  read_finite(in, head, 12, path, "branch point header");
  if (head[11] != static_cast<double>(n))
    fail("{}: the checkpoint is for {} unknowns, this case has {} (a different grid?)", path, head[11], n);
  const auto count = [](double c) { return c >= 0.0 && c <= 1e12 && c == std::floor(c); };
  if (!(head[0] >= 0.05 && head[0] <= 5.0) || !count(head[3]) || !count(head[4]) || !count(head[7]) || head[7] > 1e6)
    fail(
        "{}: the checkpoint's branch point (Mach {}, {} Newton steps, {} GMRES iterations, {} cuts) is not "
        "plausible (corrupt file?)",
        path, head[0], head[3], head[4], head[7]);
  stability::HopfBranchPoint pt;
  pt.lambda = head[0];
  pt.mu = head[1];
  pt.omega = head[2];
  pt.newton_steps = static_cast<long>(head[3]);
  pt.linear_iterations = static_cast<long>(head[4]);
  pt.ds = head[5];
  pt.ds_next = head[6];
  pt.cuts = static_cast<int>(head[7]);
  pt.fold = head[8] != 0.0;
  pt.landed = head[9] != 0.0;
  pt.wall_s = head[10];
  for (auto* v : {&pt.w, &pt.P1, &pt.P2}) {
    v->resize(n);
    read_finite(in, v->data(), n, path, "branch point state");
  }
  return pt;
}

}  // namespace aerohopf::flutter
