// The bad-input corpus of the BVH reader (tests/corpus/bvh/): see
// tests/corpus/corpus_check.hpp for the sidecar format. Files that read are also turned into
// a creature (bvh_to_creature). Deep hierarchies are generated here.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "sim/sim.hpp"
#include "tests/corpus/corpus_check.hpp"

using namespace evo;
using namespace evo::sim;

TEST_CASE("bvh corpus: every file gives its expected outcome", "[corpus]") {
  const std::vector<corpus::Case> cases = corpus::cases("bvh");
  REQUIRE(cases.size() >= 15);
  for (const corpus::Case& c : cases) {
    DYNAMIC_SECTION(c.name) {
      corpus::check(c, [&] {
        const BvhSkeleton s = read_bvh(c.text, c.path);
        validate(bvh_to_creature(s, JointLimits{}));
      });
    }
  }
}

TEST_CASE("bvh corpus: the CRLF and tab copy of thesis-sims.bvh reads the same", "[corpus]") {
  const BvhSkeleton crlf = read_bvh_file(corpus::directory("bvh") + "/crlf-tabs.bvh");
  const BvhSkeleton lf = read_bvh_file(std::string(EVO_TEST_DATA) + "/thesis-sims.bvh");
  REQUIRE(crlf.joints.size() == lf.joints.size());
  for (size_t j = 0; j < lf.joints.size(); ++j) {
    CHECK(crlf.joints[j].name == lf.joints[j].name);
    CHECK(crlf.joints[j].parent == lf.joints[j].parent);
    CHECK(crlf.joints[j].channels == lf.joints[j].channels);
    CHECK(crlf.joints[j].line == lf.joints[j].line);
  }
  CHECK(crlf.frames == lf.frames);
  CHECK(crlf.frame_time == lf.frame_time);
  CHECK(crlf.motion == lf.motion);
}

TEST_CASE("bvh reader: a hierarchy nested 5000 deep is a ParseError, not a stack overflow", "[corpus]") {
  std::string text = "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n";
  const int depth = 5000;
  for (int i = 1; i < depth; ++i)
    text += "JOINT j" + std::to_string(i) + "\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\n";
  text += "End Site\n{\nOFFSET 0 1 0\n}\n";
  for (int i = 0; i < depth; ++i) text += "}\n";
  text += "MOTION\nFrames: 0\nFrame Time: 0.01\n";
  const ParseError e = corpus::error_of([&] { read_bvh(text, "deep.bvh"); });
  CHECK(e.file() == "deep.bvh");
  CHECK(e.line() > 1000 * 4);
  CHECK_THAT(e.message(), Catch::Contains("deep"));
}
