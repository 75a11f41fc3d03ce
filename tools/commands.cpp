// glint detect, glint place, glint info.
#include "commands.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include <CLI/CLI.hpp>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "glint/glint.hpp"
#include "import_report.hpp"
#include "mesh_io.hpp"
#include "scene_defaults.hpp"
#include "truth.hpp"

namespace glint::tools {

glm::vec3 parse_vector(const std::string& text, const char* what) {
  std::vector<float> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    float x = 0;
    try {
      x = std::stof(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && item[used] == ' ') ++used;
    if (item.empty() || used != item.size() || !std::isfinite(x))
      throw UsageError(std::string(what) + ": malformed vector '" + text + "' (want X,Y,Z)");
    v.push_back(x);
  }
  if (v.size() != 3 || (!text.empty() && text.back() == ','))
    throw UsageError(std::string(what) + ": malformed vector '" + text + "' (want X,Y,Z)");
  return {v[0], v[1], v[2]};
}

void add_common_options(CLI::App& app, CommonArgs& a) {
  app.add_option("--h", a.h, "halfway vector X,Y,Z");
  app.add_option("--light", a.light, "direction to the (distant) light X,Y,Z");
  app.add_option("--view", a.view, "direction to the (distant) viewer X,Y,Z");
  app.add_option("--isa", a.isa, "scalar, sse4_1, avx2, avx512 (x86-64), neon (AArch64); default: the best this CPU has");
  app.add_option("--out", a.out, "write one byte per triangle here");
  app.add_flag("--json", a.json, "print the summary as one JSON object");
}

namespace {

struct Prepared {
  LoadedMesh loaded;
  TriangleNormals tris;
  glm::vec3 h;
};

glm::vec3 nonzero(const glm::vec3& v, const char* what) {
  if (v == glm::vec3(0.0f)) throw UsageError(std::string(what) + ": zero vector");
  return v;
}

// Everything that can be wrong with the arguments is checked here, before
// any output is produced.
Prepared prepare_inputs(const CommonArgs& a) {
  if (!a.h.empty() && (!a.light.empty() || !a.view.empty()))
    throw UsageError("give either --h or --light/--view, not both");
  Prepared p;
  if (!a.h.empty()) {
    // In double: float's squared length overflows past about 1.8e19 and
    // underflows below about 1e-23, and the library takes any finite h.
    p.h = glm::vec3(glm::normalize(glm::dvec3(nonzero(parse_vector(a.h, "--h"), "--h"))));
  } else {
    const glm::vec3 l = a.light.empty() ? default_light_direction() : nonzero(parse_vector(a.light, "--light"), "--light");
    const glm::vec3 v = a.view.empty() ? default_view_direction() : nonzero(parse_vector(a.view, "--view"), "--view");
    p.h = halfway(l, v);
    if (p.h == glm::vec3(0.0f)) throw UsageError("--light and --view are opposite: no halfway vector");
  }
  if (!a.isa.empty()) {
    const auto isa = parse_isa(a.isa);
    if (!isa) throw UsageError("--isa: unknown ISA '" + a.isa + "' (scalar, sse4_1, avx2, avx512, neon)");
    try {
      force_isa(*isa);
    } catch (const std::invalid_argument&) {
      std::string have;
      for (Isa i : supported_isas()) have += (have.empty() ? "" : ", ") + std::string(to_string(i));
      throw UsageError("--isa: " + a.isa + " is not supported by this CPU or build (it has: " + have + ")");
    }
  }
  p.loaded = load_for_tool(a.mesh);
  p.tris = TriangleNormals::gather(p.loaded.mesh.normals, p.loaded.mesh.indices);
  return p;
}

void write_bytes(const std::string& path, const void* data, std::size_t n) {
  std::ofstream f(path, std::ios::binary);
  if (!f || !f.write(static_cast<const char*>(data), std::streamsize(n)))
    throw UsageError(path + ": cannot write");
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

nlohmann::json common_json(const char* command, const CommonArgs& a, const Prepared& p, double seconds,
                           const ShininessChoice& choice) {
  nlohmann::json j = {{"command", command},
          {"mesh", a.mesh},
          {"triangles", p.tris.size()},
          {"normals_generated", p.loaded.normals_generated},
          {"generated_normals", p.loaded.generated_normals},
          {"h", {p.h.x, p.h.y, p.h.z}},
          {"isa", std::string(to_string(active_isa()))},
          {"milliseconds", seconds * 1e3},
          {"triangles_per_second", double(p.tris.size()) / seconds}};
  add_scene_json(j, p.loaded, choice);
  return j;
}

void print_common(const CommonArgs& a, const Prepared& p, double seconds) {
  std::printf("mesh       %s%s\n", a.mesh.c_str(), p.loaded.normals_generated ? " (normals generated)" : "");
  std::printf("triangles  %zu\n", p.tris.size());
  std::printf("scene      %s\n", scene_summary(p.loaded).c_str());
  std::printf("h          (%.6f, %.6f, %.6f)\n", p.h.x, p.h.y, p.h.z);
  std::printf("isa        %s\n", std::string(to_string(active_isa())).c_str());
  std::printf("time       %.3f ms, %.1f M triangles/s\n", seconds * 1e3, double(p.tris.size()) / seconds / 1e6);
}

}  // namespace

namespace {

// The index's answer and timings next to the scans' (glint detect --index).
struct IndexReport {
  double build_seconds = 0, query_seconds = 0, prepared_scan_seconds = 0;
  std::size_t hits = 0, memory_bytes = 0, prepared_bytes = 0, entries = 0, overflow = 0;
  std::uint32_t resolution = 0;
  std::string strategy;  // "cells", "culled scan" or "plain scan"
  std::size_t scan_blocks = 0;
  bool agrees = false;  // the same triangles as the fused scan
};

// Mean time of fn() over repeats filling at least ~20 ms (at least 3 runs).
template <class F>
double mean_seconds(F&& fn) {
  int runs = 0;
  const auto t0 = std::chrono::steady_clock::now();
  do {
    fn();
    ++runs;
  } while (runs < 3 || seconds_since(t0) < 0.02);
  return seconds_since(t0) / runs;
}

IndexReport run_index(Method method, const Prepared& p, const std::vector<std::uint8_t>& scan) {
  IndexReport r;
  const auto t0 = std::chrono::steady_clock::now();
  const NormalIndex index = NormalIndex::build(method, p.tris.view());
  r.build_seconds = seconds_since(t0);
  std::vector<std::uint32_t> hits;
  index.query(p.h, hits);  // warm-up
  r.query_seconds = mean_seconds([&] { index.query(p.h, hits); });
  r.hits = hits.size();
  std::vector<std::uint32_t> expected;
  for (std::size_t i = 0; i < scan.size(); ++i)
    if (scan[i]) expected.push_back(std::uint32_t(i));
  r.agrees = hits == expected;
  const glint::Prepared prepared = prepare(method, p.tris.view());
  std::vector<std::uint8_t> out(p.tris.size());
  detect(prepared, p.h, out);
  r.prepared_scan_seconds = mean_seconds([&] { detect(prepared, p.h, out); });
  r.memory_bytes = index.memory_bytes();
  r.prepared_bytes = prepared.memory_bytes();
  r.entries = index.filed_entries();
  r.overflow = index.overflow_count();
  r.resolution = index.resolution();
  r.scan_blocks = index.scan_blocks();
  r.strategy = index.strategy() == glint::IndexStrategy::cells ? "cells"
               : r.scan_blocks                                  ? "culled scan"
                                                                : "plain scan";
  return r;
}

}  // namespace

int run_detect(const DetectArgs& args) {
  const auto method = parse_method(args.method);
  if (!method) throw UsageError("--method: unknown method '" + args.method + "' (paper_xoy, paper, safe, exact, cone)");
  if (args.index && *method != Method::safe && *method != Method::exact)
    throw UsageError("--index: the index serves --method safe or exact, not " + args.method);
  // (A bound: each sample is an oracle call per triangle; 2^31 of them ran for days.)
  if (args.truth_samples < 0 || args.truth_samples > 1000000)
    throw UsageError("--truth-samples: " + std::to_string(args.truth_samples) + " is out of range (0 to 1000000)");
  const Prepared p = prepare_inputs(args.common);
  std::vector<std::uint8_t> out(p.tris.size());
  detect(*method, p.tris.view(), p.h, out);  // warm-up: page in, resolve dispatch
  const auto t0 = std::chrono::steady_clock::now();
  detect(*method, p.tris.view(), p.h, out);
  const double seconds = seconds_since(t0);
  std::size_t flagged = 0;
  for (auto b : out) flagged += b;
  const std::optional<TruthTally> truth =
      args.truth_samples > 0 ? std::optional(tally_against_truth(std::span(&*method, 1), p.tris,
                                                                 {args.truth_samples, args.truth_seed})[0])
                             : std::nullopt;
  if (!args.common.out.empty()) write_bytes(args.common.out, out.data(), out.size());
  IndexReport ix;
  if (args.index) ix = run_index(*method, p, out);
  if (args.common.json) {
    auto j = common_json("detect", args.common, p, seconds, ShininessChoice{});
    j["method"] = args.method;
    j["flagged"] = flagged;
    if (args.index)
      j["index"] = {{"build_milliseconds", ix.build_seconds * 1e3},
                    {"query_microseconds", ix.query_seconds * 1e6},
                    {"prepared_scan_microseconds", ix.prepared_scan_seconds * 1e6},
                    {"fused_scan_microseconds", seconds * 1e6},
                    {"hits", ix.hits},
                    {"agrees_with_scan", ix.agrees},
                    {"strategy", ix.strategy},
                    {"scan_blocks", ix.scan_blocks},
                    {"resolution", ix.resolution},
                    {"memory_bytes", ix.memory_bytes},
                    {"prepared_bytes", ix.prepared_bytes},
                    {"entries_per_triangle", double(ix.entries) / double(std::max<std::size_t>(p.tris.size(), 1))},
                    {"overflow", ix.overflow}};
    if (truth) j["truth"] = truth_json(*truth, args.truth_samples, args.truth_seed);
    std::printf("%s\n", j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  } else {
    print_common(args.common, p, seconds);
    std::printf("method     %s\n", args.method.c_str());
    std::printf("flagged    %zu (%.4f%%) may hold the highlight centre\n", flagged,
                100.0 * double(flagged) / double(out.size()));
    if (args.index) {
      if (ix.strategy == "cells")
        std::printf("index      cells, R = %u, %.2f entries per triangle, %zu in overflow, %.1f MB (prepared: %.1f MB)\n",
                    ix.resolution, double(ix.entries) / double(std::max<std::size_t>(p.tris.size(), 1)), ix.overflow,
                    double(ix.memory_bytes) / 1e6, double(ix.prepared_bytes) / 1e6);
      else
        std::printf("index      %s, %zu blocks, %.1f MB (prepared: %.1f MB)\n", ix.strategy.c_str(), ix.scan_blocks,
                    double(ix.memory_bytes) / 1e6, double(ix.prepared_bytes) / 1e6);
      std::printf("  build    %.3f ms\n", ix.build_seconds * 1e3);
      std::printf("  query    %.3f us: %zu triangles, %s the scan\n", ix.query_seconds * 1e6, ix.hits,
                  ix.agrees ? "the same as" : "DIFFERENT FROM");
      std::printf("  scans    fused %.3f us, prepared %.3f us: query %.2fx the speed of the prepared scan\n",
                  seconds * 1e6, ix.prepared_scan_seconds * 1e6, ix.prepared_scan_seconds / ix.query_seconds);
    }
    if (truth)
      std::printf("truth      %d h per triangle (seed %llu): %zu truly inside, accepted %.4fx that, missed %zu "
                  "(%.4f%%)\n", args.truth_samples, static_cast<unsigned long long>(args.truth_seed),
                  truth->truly_inside, truth->accepted_per_true(), truth->missed, 100.0 * truth->miss_rate());
  }
  // The index promises the scan's exact answer: a difference is a bug.
  return args.index && !ix.agrees ? 3 : 0;
}

namespace {

// The triangles that share a spot: with --shininess all of them, else one
// group per distinct exponent among the materials (docs/materials.md §4; a
// scene's many materials often share one).
struct SpotGroup {
  Spot spot;
  std::vector<std::uint32_t> triangles;  // empty: all, in order
  TriangleNormals normals;               // when `triangles` is not empty: theirs
  std::vector<Placement> out;
};

std::vector<SpotGroup> spot_groups(const Prepared& p, const ShininessChoice& choice, float cutoff) {
  std::vector<SpotGroup> groups;
  std::vector<std::size_t> slot(p.loaded.materials.size());  // material -> group
  for (std::size_t m = 0; m < p.loaded.materials.size(); ++m) {
    const Spot spot{float(choice.of(p.loaded.materials[m])), cutoff};
    const auto same = std::find_if(groups.begin(), groups.end(),
                                   [&](const SpotGroup& g) { return g.spot.shininess == spot.shininess; });
    slot[m] = std::size_t(same - groups.begin());
    if (same == groups.end()) groups.push_back({spot, {}, {}, {}});
  }
  if (groups.size() == 1) return groups;
  for (std::uint32_t t = 0; t < p.loaded.triangle_material.size(); ++t)
    groups[slot[p.loaded.triangle_material[t]]].triangles.push_back(t);
  for (SpotGroup& g : groups) {
    std::vector<std::uint32_t> indices;
    indices.reserve(3 * g.triangles.size());
    for (std::uint32_t t : g.triangles)
      indices.insert(indices.end(), &p.loaded.mesh.indices[3 * t], &p.loaded.mesh.indices[3 * t] + 3);
    g.normals = TriangleNormals::gather(p.loaded.mesh.normals, indices);
  }
  return groups;
}

}  // namespace

int run_place(const PlaceArgs& args) {
  const ShininessChoice choice{args.shininess_given ? std::optional(args.shininess) : std::nullopt};
  try {
    spot_radius(Spot{float(args.shininess_given ? args.shininess : kDefaultShininess), float(args.cutoff)});
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--shininess/--cutoff: ") + e.what());
  }
  const Prepared p = prepare_inputs(args.common);
  std::vector<SpotGroup> groups = spot_groups(p, choice, float(args.cutoff));
  auto classify = [&] {
    for (SpotGroup& g : groups) {
      const TriangleNormalsView view = g.triangles.empty() ? p.tris.view() : g.normals.view();
      g.out.resize(view.count);
      place(view, p.h, g.spot, g.out);
    }
  };
  classify();  // warm-up: page in, resolve dispatch
  const auto t0 = std::chrono::steady_clock::now();
  classify();
  const double seconds = seconds_since(t0);
  std::vector<Placement> out(p.tris.size());
  for (const SpotGroup& g : groups)
    for (std::size_t k = 0; k < g.out.size(); ++k) out[g.triangles.empty() ? k : g.triangles[k]] = g.out[k];
  std::size_t counts[5] = {};
  for (Placement c : out) counts[int(c)]++;
  if (!args.common.out.empty()) write_bytes(args.common.out, out.data(), out.size());
  auto degrees = [](Spot s) { return spot_radius(s) * 180.0 / M_PI; };
  if (args.common.json) {
    auto j = common_json("place", args.common, p, seconds, choice);
    j["shininess"] = choice.given ? nlohmann::json(args.shininess) : nlohmann::json("per material");
    j["cutoff"] = args.cutoff;
    if (choice.given) j["spot_radius_degrees"] = degrees(groups[0].spot);
    for (std::size_t m = 0; m < p.loaded.materials.size(); ++m)
      j["materials"][m]["spot_radius_degrees"] =
          degrees(Spot{float(choice.of(p.loaded.materials[m])), float(args.cutoff)});
    for (int k = 0; k < 5; ++k) j["classes"][std::string(to_string(Placement(k)))] = counts[k];
    std::printf("%s\n", j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  } else {
    print_common(args.common, p, seconds);
    if (choice.given)
      std::printf("spot       shininess %g, cutoff %g: radius %.3f°\n", args.shininess, args.cutoff,
                  degrees(groups[0].spot));
    // One line per distinct exponent and source (a scene may have hundreds of materials).
    std::vector<std::pair<std::pair<float, std::string>, std::vector<std::string>>> lines;
    for (std::size_t m = 0; !choice.given && m < p.loaded.materials.size(); ++m) {
      const Material& mat = p.loaded.materials[m];
      const std::pair<float, std::string> key{float(choice.of(mat)), choice.source_of(mat)};
      auto line = std::find_if(lines.begin(), lines.end(), [&](const auto& l) { return l.first == key; });
      if (line == lines.end()) line = lines.insert(lines.end(), {key, {}});
      line->second.push_back(mat.name);
    }
    for (const auto& [key, names] : lines) {
      std::string list;
      for (std::size_t k = 0; k < names.size() && k < 3; ++k) list += (k ? ", " : "") + names[k];
      if (names.size() > 3) list += ", ...";
      std::printf("spot       shininess %g (%s), cutoff %g: radius %.3f°: %zu material%s (%s)\n", key.first,
                  key.second.c_str(), args.cutoff, degrees(Spot{key.first, float(args.cutoff)}), names.size(),
                  names.size() == 1 ? "" : "s", list.c_str());
    }
    for (int k = 0; k < 5; ++k)
      std::printf("  %-17s %10zu (%.4f%%)\n", std::string(to_string(Placement(k))).c_str(), counts[k],
                  100.0 * double(counts[k]) / double(out.size()));
  }
  return 0;
}

int run_info(const std::string& mesh) {
  const std::optional<LoadedMesh> loaded = mesh.empty() ? std::nullopt : std::optional(load_for_tool(mesh));
  std::printf("glint %s\n", std::string(version()).c_str());
  std::string isas;
  for (Isa i : supported_isas()) isas += (isas.empty() ? "" : " ") + std::string(to_string(i));
  std::printf("supported  %s\n", isas.c_str());
  std::printf("active     %s\n", std::string(to_string(active_isa())).c_str());
  std::printf("compiler   g++ %s\n", __VERSION__);
#if defined(__aarch64__)
  constexpr const char* isa_flags = "neon: AArch64 baseline, no -m flag";
#else
  constexpr const char* isa_flags = "-msse4.1 | -mavx2 | -mavx512f -mavx512dq -mavx512bw -mavx512vl";
#endif
  std::printf("build      %s; kernels -ffp-contract=off, per-ISA objects at -O2 (%s)\n", GLINT_TOOL_BUILD_TYPE,
              isa_flags);
  if (loaded) print_scene(mesh, *loaded, ShininessChoice{});
  return 0;
}

}  // namespace glint::tools
