// The conformance suite as a library (check/check.h, twintrace check-backend): every built-in
// backend passes every case it runs; the cases are the ones named in check.h, each with answers;
// a backend that answers wrong fails with its first differing ray; the verb's exit codes.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <set>
#include <string>

#include "backends/table.h"
#include "check/check.h"
#include "support.h"

using namespace tt;

namespace {

class CheckBuiltin : public ::testing::TestWithParam<std::string> {};

// Every case passes, under every structure the entry declares (each a target of its own).
TEST_P(CheckBuiltin, EveryCasePasses) {
  const BackendEntry& e = findBackend(GetParam());
  const std::vector<check::CaseResult> cases = check::checkBackend(e);
  ASSERT_FALSE(cases.empty());
  int ran = 0;
  std::set<std::string> where;
  for (const check::CaseResult& c : cases) {
    where.insert(c.where);
    EXPECT_TRUE(c.pass()) << check::formatCase(c);
    if (!c.skipped.empty()) continue;
    EXPECT_GT(c.answers, 0) << c.name << " [" << c.where << "]";
    ++ran;
  }
  EXPECT_GE(ran, 20);
  EXPECT_EQ(where.size(), 2 * std::max<size_t>(1, e.structures.size()));  // two scenes
}

INSTANTIATE_TEST_SUITE_P(Builtins, CheckBuiltin, ::testing::ValuesIn(backendNames()),
                         [](const auto& p) {
                           std::string s = p.param;
                           for (char& ch : s)
                             if (ch == '-') ch = '_';
                           return s;
                         });

// The default backend, but every closest hit beyond t = 50 is missed.
class ShortSighted final : public Backend {
 public:
  explicit ShortSighted(std::unique_ptr<Backend> inner) : inner_(std::move(inner)) {}
  std::string name() const override { return "short-sighted"; }
  bool intersect(const Ray& ray, Hit& hit, TraceCounters* counters) const override {
    Hit h = hit;
    if (!inner_->intersect(ray, h, counters) || h.t > 50.0f) return false;
    hit = h;
    return true;
  }
  bool occluded(const Ray& ray, TraceCounters* counters) const override {
    return inner_->occluded(ray, counters);
  }

 private:
  std::unique_ptr<Backend> inner_;
};

TEST(Check, AWrongBackendFailsWithItsFirstRay) {
  BackendEntry e = defaultBackend();
  e.name = "short-sighted";
  e.capabilities = 0;
  e.structures.clear();
  e.make = [](const Scene& s, const Options& o) -> std::unique_ptr<Backend> {
    return std::make_unique<ShortSighted>(defaultBackend().make(s, o));
  };
  int failed = 0;
  for (const check::CaseResult& c : check::checkBackend(e)) {
    if (c.name != "closest random" || c.pass()) continue;
    ++failed;
    const std::string line = check::formatCase(c);
    EXPECT_NE(line.find("FAIL closest random"), std::string::npos) << line;
    EXPECT_NE(line.find("first: org ("), std::string::npos) << line;
    EXPECT_NE(line.find("got miss, expected object"), std::string::npos) << line;
  }
  EXPECT_EQ(failed, 2);  // on both scenes
}

// The verb: exit 0 on a built-in, 4 naming the file for a plugin that is not there, 4 for an
// unknown name.
TEST(CheckVerb, ExitCodes) {
  const std::string tt = TT_BINARY;
  const auto ok = tt::testing::runShell(tt + " check-backend embree --threads 2");
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(ok.out.find("PASS closest random"), std::string::npos) << ok.out;
  const auto missing = tt::testing::runShell(tt + " check-backend /nonexistent/libx.so");
  EXPECT_EQ(missing.code, 4) << missing.out;
  EXPECT_NE(missing.out.find("/nonexistent/libx.so"), std::string::npos) << missing.out;
  EXPECT_EQ(tt::testing::runShell(tt + " check-backend nosuchbackend").code, 4);
}

}  // namespace
