// The thread-safety promises of include/glint/glint.hpp and index.hpp, tried
// with real threads (CTest label `threads`: .ci/run runs every test with that
// label under ThreadSanitizer, so a data race fails CI, not only a wrong byte):
// - the automatic ISA choice, resolved by many threads at once on first use;
// - detect (fused, both forms of h), place, prepare and detect(Prepared), and
//   NormalIndex::query/query_spot (cells and the culled scan) from several
//   threads at once, each thread
//   checking its bytes against a single-threaded run;
// - force_isa/reset_isa switching the path while those calls run: each call
//   runs wholly on one path and every path writes the same bytes, so the
//   answers must not change.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include <atomic>
#include <random>
#include <thread>
#include <vector>

#include "glint/glint.hpp"
#include "support/soa.hpp"

using glint::Method;
using glint::test::Soa;

namespace {

constexpr int kThreads = 4;

const Soa& corpus() {
  static const Soa s = [] {
    std::mt19937_64 rng(31);
    return glint::test::random_corpus(rng, 3000);
  }();
  return s;
}

const glm::vec3 kH(0.3f, -0.5f, 0.8f);
const glint::Spot kSpot{64.0f};

// One of each call, its bytes concatenated: what every thread must reproduce.
std::vector<std::uint8_t> all_answers(const glint::Prepared* prepared) {
  const Soa& s = corpus();
  std::vector<std::uint8_t> bytes, out(s.size());
  for (Method m : glint::all_methods) {
    glint::detect(m, s.view(), kH, out);
    bytes.insert(bytes.end(), out.begin(), out.end());
    glint::detect(m, s.view(), s.h_view(), out);
    bytes.insert(bytes.end(), out.begin(), out.end());
  }
  std::vector<glint::Placement> placed(s.size());
  glint::place(s.view(), kH, kSpot, placed);
  for (glint::Placement p : placed) bytes.push_back(std::uint8_t(p));
  glint::place(s.view(), s.h_view(), kSpot, placed);
  for (glint::Placement p : placed) bytes.push_back(std::uint8_t(p));
  // A fresh prepare on this thread, and the shared one.
  const glint::Prepared mine = glint::prepare(Method::safe, s.view());
  glint::detect(mine, kH, out);
  bytes.insert(bytes.end(), out.begin(), out.end());
  if (prepared) {
    glint::detect(*prepared, s.h_view(), out);
    bytes.insert(bytes.end(), out.begin(), out.end());
  }
  return bytes;
}

template <class Work>
void on_threads(Work work) {
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) threads.emplace_back([&work, t] { work(t); });
  for (auto& th : threads) th.join();
}

}  // namespace

TEST_CASE("threads: the automatic ISA choice, made by many threads at once on first use") {
  // First in this file, so first in the process: nothing has resolved it yet.
  std::vector<glint::Isa> seen(kThreads);
  on_threads([&](int t) { seen[std::size_t(t)] = glint::active_isa(); });
  for (glint::Isa isa : seen) CHECK(isa == glint::supported_isas().front());
}

TEST_CASE("threads: detect, place, prepare and prepared detect from several threads at once") {
  const glint::Prepared shared = glint::prepare(Method::exact, corpus().view());
  const auto expected = all_answers(&shared);
  std::vector<int> differ(kThreads, 0);
  on_threads([&](int t) {
    for (int round = 0; round < 3; ++round) differ[std::size_t(t)] += all_answers(&shared) != expected;
  });
  for (int d : differ) CHECK(d == 0);
}

TEST_CASE("threads: NormalIndex queries from several threads at once") {
  const Soa& s = corpus();
  // Cells or the rule's choice, and the culled scan, whose hits are sorted
  // in a per-thread bitmap.
  for (const glint::IndexPlan plan : {glint::IndexPlan::automatic, glint::IndexPlan::culled_scan}) {
    const glint::NormalIndex index = glint::NormalIndex::build(Method::safe, s.view(), {0, plan});
    std::vector<glm::vec3> probes;
    for (std::size_t i = 0; i < 200; ++i) probes.push_back(s.h(i * 7 % s.size()));
    std::vector<std::vector<std::uint32_t>> hits(probes.size()), lit(probes.size());
    for (std::size_t p = 0; p < probes.size(); ++p) {
      index.query(probes[p], hits[p]);
      index.query_spot(probes[p], kSpot, lit[p]);
    }
    std::vector<int> differ(kThreads, 0);
    on_threads([&](int t) {
      std::vector<std::uint32_t> h, l;
      for (std::size_t k = 0; k < probes.size(); ++k) {
        const std::size_t p = (k + std::size_t(t) * 53) % probes.size();
        index.query(probes[p], h);
        index.query_spot(probes[p], kSpot, l);
        differ[std::size_t(t)] += h != hits[p] || l != lit[p];
      }
    });
    for (int d : differ) CHECK(d == 0);
  }
}

TEST_CASE("threads: force_isa and reset_isa racing with running calls") {
  const glint::Prepared shared = glint::prepare(Method::safe, corpus().view());
  const auto expected = all_answers(&shared);
  const auto isas = glint::supported_isas();
  std::atomic<bool> done{false};
  std::atomic<long> switches{0};
  std::thread switcher([&] {
    for (std::size_t i = 0; !done.load(); ++i) {
      if (i % (isas.size() + 1) == isas.size())
        glint::reset_isa();
      else
        glint::force_isa(isas[i % (isas.size() + 1)]);
      (void)glint::active_isa();
      switches.fetch_add(1);
      std::this_thread::yield();
    }
  });
  std::vector<int> differ(kThreads, 0);
  on_threads([&](int t) {
    for (int round = 0; round < 20; ++round) differ[std::size_t(t)] += all_answers(&shared) != expected;
  });
  done = true;
  switcher.join();
  glint::reset_isa();
  MESSAGE(switches.load() << " switches of the path during the calls");
  CHECK(switches.load() > 0);
  for (int d : differ) CHECK(d == 0);
}
