// `glint figure`, run as a user would: every kind writes a well-formed SVG
// and a valid PNG on its built-in example; the accuracy chart shows exactly
// the numbers `glint detect --truth-samples` prints; the figures committed in
// docs/figures are what the tool draws today, byte for byte. Also the SVG
// writer's own contract (numbers, escaping).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "glint/glint.hpp"
#include "tests/support/run_command.hpp"
#include "tools/png.hpp"
#include "tools/svg.hpp"

namespace fs = std::filesystem;

namespace {

using glint::test::Run;
using glint::test::slurp;

const fs::path& scratch() {
  static const fs::path dir = glint::test::make_scratch("glint_figure_tests");
  return dir;
}

Run run_command(const std::string& command) { return glint::test::run_command(scratch(), command); }
Run run(const std::string& args) { return run_command(std::string(GLINT_TOOL) + " " + args); }

// Well-formed XML as far as an SVG file needs: one root element, every tag
// closed in order, attribute values quoted, only the five named entities or
// numeric ones, no '<' in text. Returns "" or what is wrong.
std::string xml_problem(const std::string& s) {
  std::size_t i = 0;
  if (s.rfind("<?xml", 0) == 0) {
    i = s.find("?>");
    if (i == std::string::npos) return "unterminated XML declaration";
    i += 2;
  }
  std::vector<std::string> open;
  int roots = 0;
  const auto entity_ok = [&](std::size_t at) {
    for (const char* e : {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"})
      if (s.compare(at, std::strlen(e), e) == 0) return true;
    return s.compare(at, 2, "&#") == 0 && s.find(';', at) != std::string::npos;
  };
  while (i < s.size()) {
    if (s[i] != '<') {
      if (s[i] == '&' && !entity_ok(i)) return "bad entity at " + std::to_string(i);
      if (open.empty() && !std::isspace(static_cast<unsigned char>(s[i]))) return "text outside the root";
      ++i;
      continue;
    }
    const bool closing = s[i + 1] == '/';
    std::size_t j = i + (closing ? 2 : 1);
    const std::size_t name_start = j;
    while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '-' || s[j] == ':')) ++j;
    const std::string name = s.substr(name_start, j - name_start);
    if (name.empty()) return "tag without a name at " + std::to_string(i);
    if (closing) {
      if (open.empty() || open.back() != name) return "</" + name + "> does not close the open tag";
      open.pop_back();
      if (s[j] != '>') return "junk in </" + name + ">";
      i = j + 1;
      continue;
    }
    // Attributes: name="value", values without '<' and with valid entities.
    while (true) {
      while (j < s.size() && std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      if (j >= s.size()) return "unterminated <" + name + ">";
      if (s[j] == '>' || s.compare(j, 2, "/>") == 0) break;
      const std::size_t attr = j;
      while (j < s.size() && s[j] != '=' && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
      if (j == attr || s[j] != '=' || s[j + 1] != '"') return "bad attribute in <" + name + ">";
      const std::size_t end = s.find('"', j + 2);
      if (end == std::string::npos) return "unterminated attribute in <" + name + ">";
      for (std::size_t k = j + 2; k < end; ++k) {
        if (s[k] == '<') return "'<' in an attribute of <" + name + ">";
        if (s[k] == '&' && !entity_ok(k)) return "bad entity in <" + name + ">";
      }
      j = end + 1;
    }
    if (open.empty() && ++roots > 1) return "more than one root element";
    if (s[j] == '>') {
      open.push_back(name);
      i = j + 1;
    } else {
      i = j + 2;
    }
  }
  if (!open.empty()) return "<" + open.back() + "> never closed";
  return roots == 1 ? "" : "no root element";
}

std::uint32_t big_endian(const std::string& s, std::size_t at) {
  return std::uint32_t(std::uint8_t(s[at])) << 24 | std::uint32_t(std::uint8_t(s[at + 1])) << 16 |
         std::uint32_t(std::uint8_t(s[at + 2])) << 8 | std::uint32_t(std::uint8_t(s[at + 3]));
}

// The PNG signature, IHDR first (13 bytes), IEND last and empty, every chunk
// length consistent with the file's; then libpng decodes it. Returns the size.
std::pair<int, int> check_png(const fs::path& path) {
  const std::string s = slurp(path);
  REQUIRE(s.size() > 8 + 25 + 12);
  CHECK(s.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
  CHECK(big_endian(s, 8) == 13);
  CHECK(s.compare(12, 4, "IHDR") == 0);
  std::size_t at = 8;
  std::string last;
  while (at + 12 <= s.size()) {
    const std::uint32_t length = big_endian(s, at);
    last = s.substr(at + 4, 4);
    at += 12 + length;
  }
  CHECK(at == s.size());
  CHECK(last == "IEND");
  CHECK(big_endian(s, s.size() - 12) == 0);
  const auto image = glint::tools::read_png(path.string());
  return {image.width, image.height};
}

std::string bunny() { return std::string(GLINT_TEST_DATA) + "/bunny.obj"; }

std::string two_decimals(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

}  // namespace

TEST_CASE("svg writer: fixed numbers, escaped text, well-formed output") {
  using namespace glint::tools::draw;
  CHECK(svg_number(12.5) == "12.5");
  CHECK(svg_number(3.0) == "3");
  CHECK(svg_number(-0.001) == "0");
  CHECK(svg_number(-2.345) == "-2.35");
  CHECK(svg_number(0.1 + 0.2) == "0.3");
  CHECK_THROWS_AS(svg_number(std::nan("")), std::invalid_argument);
  CHECK(xml_escape("a<b & \"c\" 'd'>") == "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;");
  CHECK_THROWS_AS(xml_escape(std::string("bell\a")), std::invalid_argument);
  Drawing d;
  d.width = 100, d.height = 50;
  d.add(Path{{{0, 0}, {10, 20}}, false, stroked({1, 2, 3}, 1.5, 4)});
  d.add(Circle{{5, 5}, 2, filled({255, 0, 0}, 0.5)});
  d.add(Text{{1, 2}, "M_ab < N'a & co", 13, {0, 0, 0}, Anchor::middle, true});
  const std::string svg = to_svg(d);
  CHECK(xml_problem(svg) == "");
  CHECK(svg.find("stroke-dasharray=\"4\"") != std::string::npos);
  CHECK(svg.find("fill-opacity=\"0.5\"") != std::string::npos);
  CHECK(svg.find(">M_ab &lt; N&apos;a &amp; co</text>") != std::string::npos);
  CHECK(to_svg(d) == svg);
  // ... and the checker itself rejects what is broken.
  CHECK(xml_problem("<svg><g></svg>") != "");
  CHECK(xml_problem("<svg a=\"1\">x & y</svg>") != "");
  CHECK(xml_problem("<svg/><svg/>") != "");
  CHECK(xml_problem("<svg a=1/>") != "");
}

TEST_CASE("every figure kind writes a well-formed SVG and a valid PNG, 800 px wide") {
  const struct {
    std::string kind, args;
    std::vector<std::string> labels;  // text the SVG must show
    bool whole;                       // labels are whole text elements, not parts of one
  } kinds[] = {
      {"projection", "", {"M_ab", "M_bc", "M_ca", "N'a", "H'", "paper's b", "safe's b", "exact oracle: inside"}, false},
      {"miss", "", {"paper 0", "safe 1", "exact 1", "exact oracle: inside", "% of the projected region"}, false},
      {"placements", "", {"outside", "inside", "crossing", "covering"}, true},
      {"accuracy", "--mesh " + bunny() + " --samples 2", {"bunny", "accepted / truly inside (1 = exact)", "% of truly inside h missed", "safe"}, true},
  };
  for (const auto& k : kinds) {
    CAPTURE(k.kind);
    const fs::path svg = scratch() / (k.kind + ".svg"), png = scratch() / (k.kind + ".png");
    fs::remove(svg), fs::remove(png);
    Run r = run("figure " + k.kind + " " + k.args + " --out " + svg.string());
    CAPTURE(r.err);
    REQUIRE(r.code == 0);
    const std::string text = slurp(svg);
    CHECK(xml_problem(text) == "");
    CHECK(text.find("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"800\"") != std::string::npos);
    for (const auto& label : k.labels) {
      CAPTURE(label);
      const std::string escaped = glint::tools::draw::xml_escape(label);
      CHECK(text.find(k.whole ? ">" + escaped + "</text>" : escaped) != std::string::npos);
    }
    r = run("figure " + k.kind + " " + k.args + " --out " + png.string());
    REQUIRE(r.code == 0);
    CHECK(check_png(png).first == 800);
  }
  // The projection and miss figures take any triangle.
  const fs::path own = scratch() / "own.svg";
  REQUIRE(run("figure projection --normals 0,0,1:1,0.2,1:0.2,1,1 --h 0.3,0.3,1 --out " + own.string()).code == 0);
  CHECK(xml_problem(slurp(own)) == "");
  // The miss figure refuses an h that paper does not miss.
  fs::remove(own);
  const Run not_a_miss = run("figure miss --normals 0,0,1:1,0.2,1:0.2,1,1 --h 0.3,0.3,1 --out " + own.string());
  CHECK(not_a_miss.code == 2);
  CHECK(not_a_miss.err.find("not a miss") != std::string::npos);
  CHECK_FALSE(fs::exists(own));
  // The search finds a miss for other seeds too.
  CHECK(run("figure miss --seed 2 --out " + own.string()).code == 0);
  CHECK(xml_problem(slurp(own)) == "");
}

TEST_CASE("the accuracy chart shows glint detect's numbers; safe, exact and cone miss nothing") {
  const fs::path svg = scratch() / "accuracy.svg", data = scratch() / "accuracy.json";
  const Run r = run("figure accuracy --mesh " + bunny() + " --samples 3 --seed 7 --out " + svg.string() + " --data " +
                    data.string());
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  const auto bars = nlohmann::json::parse(slurp(data));
  REQUIRE(bars["meshes"].size() == 1);
  const auto& methods = bars["meshes"][0]["methods"];
  const std::string chart = slurp(svg);
  for (glint::Method m : glint::all_methods) {
    const std::string name(glint::to_string(m));
    CAPTURE(name);
    const Run d = run("detect " + bunny() + " --method " + name + " --truth-samples 3 --seed 7 --json");
    REQUIRE(d.code == 0);
    const auto truth = nlohmann::json::parse(d.out)["truth"];
    CHECK(truth == methods[name]);
    // The bar's label is the detect number, as the chart rounds it.
    CHECK(chart.find(">" + two_decimals(truth["accepted_per_true"].get<double>()) + "</text>") != std::string::npos);
  }
  CHECK(methods["paper"]["truly_inside"].get<int>() > 500);
  for (const char* never_misses : {"safe", "exact", "cone"}) CHECK(methods[never_misses]["missed"] == 0);
  CHECK(methods["paper"]["missed"].get<int>() > 0);
  CHECK(methods["paper_xoy"]["missed"].get<int>() > methods["paper"]["missed"].get<int>());
  CHECK(methods["exact"]["accepted_per_true"].get<double>() <= 1.02);
  // A different seed draws different h.
  const Run other = run("detect " + bunny() + " --method paper --truth-samples 3 --seed 8 --json");
  CHECK(nlohmann::json::parse(other.out)["truth"]["truly_inside"] != methods["paper"]["truly_inside"]);
}

TEST_CASE("the accuracy chart of a flat-shaded mesh: every value 0, a valid chart") {
  // No sampled h is truly inside a triangle whose corners share one normal,
  // so every bar is 0: the axis was 0 high, y_of 0/0, and the PNG path's
  // int(floor(NaN)) undefined (UBSan: signed overflow in raster.cpp).
  const fs::path cube = scratch() / "flat_cube.obj";
  {
    std::ofstream f(cube);
    f << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
         "vn 0 0 -1\nvn 0 0 1\nvn 0 -1 0\nvn 0 1 0\nvn -1 0 0\nvn 1 0 0\n"
         "f 1//1 3//1 2//1\nf 1//1 4//1 3//1\nf 5//2 6//2 7//2\nf 5//2 7//2 8//2\n"
         "f 1//3 2//3 6//3\nf 1//3 6//3 5//3\nf 4//4 7//4 3//4\nf 4//4 8//4 7//4\n"
         "f 1//5 5//5 8//5\nf 1//5 8//5 4//5\nf 2//6 3//6 7//6\nf 2//6 7//6 6//6\n";
  }
  for (const char* extension : {".svg", ".png"}) {
    const fs::path out = scratch() / (std::string("flat_accuracy") + extension);
    fs::remove(out);
    const Run r = run("figure accuracy --mesh " + cube.string() + " --samples 2 --out " + out.string());
    CAPTURE(extension);
    CAPTURE(r.err);
    CHECK(r.code == 0);
    CHECK(fs::exists(out));
    if (std::string(extension) == ".svg") CHECK(xml_problem(slurp(out)).empty());
  }
}

TEST_CASE("bad figure input: exit 2, one line naming the problem, nothing written") {
  const fs::path out = scratch() / "never.svg";
  const struct {
    std::string args, message;
  } cases[] = {
      {"figure bogus --out " + out.string(), "unknown kind"},
      {"figure projection --out " + (scratch() / "never.gif").string(), ".svg or .png"},
      {"figure projection --normals 1,0,0:0,1,0 --out " + out.string(), "--normals"},
      {"figure projection --normals 1,0,0:0,1,0:0,0,x --out " + out.string(), "malformed vector"},
      {"figure projection --normals 1,0,0:1,0,0:1,0,0 --out " + out.string(), "great circle"},
      {"figure projection --h 0,0,0 --out " + out.string(), "non-zero"},
      {"figure miss --h 0,0,1 --out " + out.string(), "both --normals and --h"},
      {"figure placements --h 0,0,1 --out " + out.string(), "projection and miss"},
      {"figure accuracy --out " + out.string(), "--mesh"},
      {"figure accuracy --mesh /nonexistent.obj --out " + out.string(), "cannot open"},
      {"figure accuracy --mesh " + bunny() + " --samples 0 --out " + out.string(), "--samples: 0 is out of range"},
      {"detect " + bunny() + " --truth-samples -1", "--truth-samples: -1 is out of range (0 to 1000000)"},
      {"detect " + bunny() + " --truth-samples 1000001", "--truth-samples: 1000001 is out of range"},
      {"figure accuracy --mesh " + bunny() + " --samples 1000001 --out " + out.string(), "--samples: 1000001 is out of range (1 to 1000000)"},
      // Both outputs are checked before either is written (the figure was
      // written, then the --data write failed).
      {"figure accuracy --mesh " + bunny() + " --samples 1 --out " + out.string() + " --data /nonexistent/d.json",
       "--data"},
      {"figure accuracy --mesh " + bunny() + " --samples 1 --out " + out.string() + " --data " + scratch().string(),
       "is a directory"},
  };
  for (const auto& c : cases) {
    fs::remove(out);
    const Run r = run(c.args);
    CAPTURE(c.args);
    CAPTURE(r.err);
    CHECK(r.code == 2);
    CHECK(r.err.find(c.message) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("regenerate: docs/figures/regenerate reproduces every committed figure byte for byte") {
  const fs::path docs = fs::path(GLINT_SOURCE_DIR) / "docs" / "figures";
  const fs::path fresh = scratch() / "regenerated";
  fs::create_directories(fresh);
  const Run r = run_command((docs / "regenerate").string() + " " + GLINT_TOOL + " " + fresh.string());
  CAPTURE(r.err);
  REQUIRE(r.code == 0);
  std::set<std::string> committed, made;
  for (const auto& e : fs::directory_iterator(docs))
    if (e.path().extension() == ".svg" || e.path().extension() == ".json") committed.insert(e.path().filename());
  for (const auto& e : fs::directory_iterator(fresh)) made.insert(e.path().filename());
  CHECK(committed == made);
  CHECK(committed.size() >= 5);
  for (const auto& name : committed) {
    CAPTURE(name);
    CHECK(slurp(docs / name) == slurp(fresh / name));
  }
}
