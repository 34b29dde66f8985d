// BVH reading: the real mocap file, the thesis's appendix C file, line ends, every parse error.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "sim/sim.hpp"

using namespace evo::sim;

namespace {

const std::string kMocap = std::string(EVO_MOCAP_DATA) + "/mocapbank-walk.bvh";
const std::string kThesis = std::string(EVO_TEST_DATA) + "/thesis-sims.bvh";

// A small valid file; line numbers are used by the error tests below.
const std::vector<std::string> kBase = {
    "HIERARCHY",                                                                // 1
    "ROOT Hips",                                                                // 2
    "{",                                                                        // 3
    "  OFFSET 0 0 0",                                                           // 4
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation", // 5
    "  JOINT Leg",                                                              // 6
    "  {",                                                                      // 7
    "    OFFSET 0 -1 0",                                                        // 8
    "    CHANNELS 3 Zrotation Xrotation Yrotation",                             // 9
    "    End Site",                                                             // 10
    "    {",                                                                    // 11
    "      OFFSET 0 -1 0",                                                      // 12
    "    }",                                                                    // 13
    "  }",                                                                      // 14
    "}",                                                                        // 15
    "MOTION",                                                                   // 16
    "Frames: 2",                                                                // 17
    "Frame Time: 0.5",                                                          // 18
    "1 2 3 4 5 6 7 8 9",                                                        // 19
    "1 2 3 4 5 6 7 8 9",                                                        // 20
};

std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

// The base file with line `n` (1-based) replaced; an empty optional-like marker "<del>" deletes it.
std::string with_line(int n, const std::string& text) {
  std::vector<std::string> l = kBase;
  if (text == "<del>") l.erase(l.begin() + (n - 1));
  else l[static_cast<size_t>(n - 1)] = text;
  return join(l);
}

// Reads `text`, requiring a ParseError at `line` whose message contains `what`; returns it.
evo::ParseError error_of(const std::string& text) {
  try {
    read_bvh(text, "bad.bvh");
  } catch (const evo::ParseError& e) {
    return e;
  }
  FAIL("no ParseError for:\n" << text);
  throw;  // unreachable
}

void check_error(const std::string& text, int line, const std::string& what) {
  const evo::ParseError e = error_of(text);
  INFO(e.what());
  CHECK(e.file() == "bad.bvh");
  CHECK(e.line() == line);
  CHECK(e.message().find(what) != std::string::npos);
}

bool same(const BvhSkeleton& a, const BvhSkeleton& b) {
  if (a.joints.size() != b.joints.size() || a.frames != b.frames || a.frame_time != b.frame_time || a.motion != b.motion)
    return false;
  for (size_t i = 0; i < a.joints.size(); ++i) {
    const BvhJoint &x = a.joints[i], &y = b.joints[i];
    if (x.name != y.name || x.parent != y.parent || x.offset != y.offset || x.channels != y.channels ||
        x.has_end_site != y.has_end_site || (x.has_end_site && x.end_site != y.end_site))
      return false;
  }
  return true;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = 0; (p = s.find(from, p)) != std::string::npos; p += to.size()) s.replace(p, from.size(), to);
  return s;
}

}  // namespace

TEST_CASE("the mocap walk imports with its 19 joints, 455 frames at 30 fps", "[sim][bvh]") {
  const BvhSkeleton s = read_bvh_file(kMocap);
  REQUIRE(s.joints.size() == 19);
  const std::vector<std::string> names = {"Hips",       "Chest",         "Chest2",     "LeftCollar", "LeftShoulder",
                                          "LeftElbow",  "LeftWrist",     "RightCollar", "RightShoulder", "RightElbow",
                                          "RightWrist", "Neck",          "Head",       "LeftHip",    "LeftKnee",
                                          "LeftAnkle",  "RightHip",      "RightKnee",  "RightAnkle"};
  for (size_t i = 0; i < names.size(); ++i) CHECK(s.joints[i].name == names[i]);
  CHECK(s.joints[0].parent == -1);
  CHECK(s.joints[s.joint_index("Head")].parent == s.joint_index("Neck"));
  CHECK(s.joints[s.joint_index("Neck")].parent == s.joint_index("Chest2"));
  CHECK(s.joints[s.joint_index("LeftHip")].parent == 0);
  CHECK(s.children(s.joint_index("Chest2")).size() == 3);
  CHECK(s.frames == 455);
  CHECK(s.frame_time == Approx(1.0 / 30.0).epsilon(1e-5));
  CHECK(s.frame_time == 0.033333);
  CHECK(s.channel_count() == 6 + 18 * 3);
  CHECK(s.motion.size() == 455u * 60u);
  const BvhJoint& chest = s.joints[1];
  CHECK(chest.offset == Vec3{-0.1728, 10.2870, 0.1254});
  CHECK(chest.channels == std::vector<BvhChannel>{BvhChannel::Zrotation, BvhChannel::Xrotation, BvhChannel::Yrotation});
  CHECK(s.joints[0].channels.size() == 6);
  const BvhJoint& ankle = s.joints[s.joint_index("LeftAnkle")];
  REQUIRE(ankle.has_end_site);
  CHECK(ankle.end_site == Vec3{1.1879, -7.4484, 17.8063});
  CHECK_FALSE(chest.has_end_site);
  CHECK(ankle.line == 86);
  // First and last values of the motion.
  CHECK(s.motion[0] == -44.0003);
  CHECK(s.motion[1] == 93.5663);
  CHECK(s.motion[59] == -6.34);
  CHECK(s.motion[60] == -43.9954);
}

TEST_CASE("the thesis's appendix C file imports", "[sim][bvh]") {
  const BvhSkeleton s = read_bvh_file(kThesis);
  REQUIRE(s.joints.size() == 5);
  CHECK(s.joints[0].name == "Body");
  CHECK(s.joints[1].name == "LeftShoulder");
  CHECK(s.joints[2].name == "LeftElbow");
  CHECK(s.joints[2].parent == 1);
  CHECK(s.joints[3].parent == 0);
  CHECK(s.joints[1].offset == Vec3{0, -0.6, 0});
  CHECK(s.joints[4].end_site == Vec3{0, 1, 0});
  CHECK(s.frames == 4);
  CHECK(s.frame_time == 0.009);
  CHECK(s.motion.size() == 4u * 18u);
  CHECK(s.motion[18 + 1] == 1.99920535);
  CHECK(s.motion[36] == -7.83367381e-12);
}

TEST_CASE("CRLF line ends and tabs read identically", "[sim][bvh]") {
  const std::string lf = evo::read_file(kThesis);
  const std::string crlf_tabs = replace_all(replace_all(lf, "\n", "\r\n"), " ", "\t \t");
  REQUIRE(crlf_tabs != lf);
  CHECK(same(read_bvh(lf), read_bvh(crlf_tabs)));
  // The mocap file itself is CRLF with tabs; an LF, spaces-only copy reads the same.
  const std::string mocap = evo::read_file(kMocap);
  REQUIRE(mocap.find("\r\n") != std::string::npos);
  const std::string plain = replace_all(replace_all(mocap, "\r\n", "\n"), "\t", " ");
  CHECK(same(read_bvh(mocap), read_bvh(plain)));
  // A file without a final newline, and a byte order mark.
  std::string no_nl = lf;
  while (!no_nl.empty() && no_nl.back() == '\n') no_nl.pop_back();
  CHECK(same(read_bvh(lf), read_bvh(no_nl)));
  CHECK(same(read_bvh(lf), read_bvh("\xEF\xBB\xBF" + lf)));
}

TEST_CASE("the base file of the error tests is valid", "[sim][bvh]") {
  const BvhSkeleton s = read_bvh(join(kBase));
  CHECK(s.joints.size() == 2);
  CHECK(s.frames == 2);
  CHECK(s.motion.size() == 18);
  // Braces on the keyword's line and a one-line End Site are accepted too.
  const BvhSkeleton t = read_bvh(
      "HIERARCHY\nROOT a {\nOFFSET 0 0 0\nCHANNELS 1 Xposition\nEnd Site { OFFSET 1 2 3 }\n}\nMOTION\nFrames: 1\nFrame Time: 1\n+5e-1\n\n");
  CHECK(t.joints[0].end_site == Vec3{1, 2, 3});
  CHECK(t.motion == std::vector<double>{0.5});
}

TEST_CASE("every bad BVH gives a ParseError with its line", "[sim][bvh]") {
  SECTION("empty file") {
    check_error("", 1, "empty file");
    check_error("  \n\t\r\n", 1, "empty file");
  }
  SECTION("missing opening brace") {
    const evo::ParseError e = error_of(with_line(7, "<del>"));
    CHECK(e.line() == 7);  // the OFFSET that follows JOINT Leg
    CHECK(e.column() == 5);
    CHECK(e.message().find("expected '{' after JOINT 'Leg'") != std::string::npos);
  }
  SECTION("missing closing brace") {
    check_error(with_line(14, "<del>"), 15, "expected '}' to close ROOT 'Hips'");
  }
  SECTION("unknown keyword") {
    const evo::ParseError e = error_of(with_line(8, "    OFSET 0 -1 0"));
    CHECK(e.line() == 8);
    CHECK(e.column() == 5);
    CHECK(e.message().find("unknown keyword 'OFSET'") != std::string::npos);
  }
  SECTION("bad number") {
    const evo::ParseError e = error_of(with_line(8, "    OFFSET 0 -1x 0"));
    CHECK(e.line() == 8);
    CHECK(e.column() == 14);
    CHECK(e.message().find("bad number '-1x'") != std::string::npos);
    check_error(with_line(19, "1 2 3 4 5 six 7 8 9"), 19, "bad number 'six'");
    check_error(with_line(8, "    OFFSET 0 -1"), 8, "OFFSET needs 3 numbers");
  }
  SECTION("non-finite numbers") {
    check_error(with_line(19, "1 2 3 4 nan 6 7 8 9"), 19, "non-finite number 'nan'");
    check_error(with_line(20, "1 2 3 4 5 6 7 8 -inf"), 20, "non-finite");
    check_error(with_line(12, "      OFFSET 0 1e999 0"), 12, "out of range");
  }
  SECTION("bad channel name") {
    const evo::ParseError e = error_of(with_line(9, "    CHANNELS 3 Zrotation Xrot Yrotation"));
    CHECK(e.line() == 9);
    CHECK(e.column() == 26);
    CHECK(e.message().find("bad channel name 'Xrot'") != std::string::npos);
    check_error(with_line(9, "    CHANNELS 3 Zrotation Zrotation Yrotation"), 9, "repeated");
  }
  SECTION("channel count mismatch") {
    check_error(with_line(9, "    CHANNELS 2 Zrotation Xrotation Yrotation"), 9, "declares 2 channels but lists 3");
    check_error(with_line(9, "    CHANNELS 4 Zrotation Xrotation Yrotation"), 9, "declares 4 channels but lists 3");
    check_error(with_line(9, "    CHANNELS x Zrotation"), 9, "bad channel count");
  }
  SECTION("Frames count exceeding the rows present") {
    const evo::ParseError e = error_of(with_line(17, "Frames: 3"));
    CHECK(e.line() == 17);
    CHECK(e.message().find("says 3 but the file ends after 2 motion rows") != std::string::npos);
    // A header promising the most frames allowed, with two rows present: a clean ParseError,
    // not an attempt to reserve frames x channels values up front (a fuzzer found 12.7 GB).
    const evo::ParseError huge = error_of(with_line(17, "Frames: 100000000"));
    CHECK(huge.line() == 17);
    CHECK(huge.message().find("says 100000000 but the file ends after 2 motion rows") != std::string::npos);
    check_error(with_line(17, "Frames: -1"), 17, "bad frame count");
    check_error(with_line(17, "Frames 2"), 17, "expected 'Frames:'");
  }
  SECTION("rows with too few or too many values") {
    check_error(with_line(19, "1 2 3 4 5 6 7 8"), 19, "has 8 values, expected 9");
    const evo::ParseError e = error_of(with_line(20, "1 2 3 4 5 6 7 8 9 10"));
    CHECK(e.line() == 20);
    CHECK(e.column() == 19);
    CHECK(e.message().find("has 10 values, expected 9") != std::string::npos);
  }
  SECTION("trailing garbage") {
    std::vector<std::string> l = kBase;
    l.push_back("");
    l.push_back("garbage");
    check_error(join(l), 22, "trailing text");
    check_error(with_line(16, "MOTION extra"), 16, "after MOTION");
  }
  SECTION("truncated files") {
    std::vector<std::string> l(kBase.begin(), kBase.begin() + 12);
    check_error(join(l), 12, "End Site of 'Leg' opened at line 10 is not closed");
    l.assign(kBase.begin(), kBase.begin() + 15);
    check_error(join(l), 15, "expected MOTION");
    l.assign(kBase.begin(), kBase.begin() + 17);
    check_error(join(l), 17, "expected 'Frame Time:'");
    check_error("HIERARCHY\nROOT Hips\n", 2, "expected '{'");
  }
  SECTION("other structural errors") {
    check_error(with_line(1, "HIERARCH"), 1, "expected HIERARCHY");
    check_error(with_line(6, "  JOINT"), 6, "needs a name");
    check_error(with_line(6, "  JOINT Hips"), 6, "duplicate joint name 'Hips'");
    check_error(with_line(6, "  JOINT Le{g"), 6, "contains a brace");
    check_error(with_line(10, "    End"), 10, "expected 'Site'");
    check_error(with_line(9, "    OFFSET 0 0 0"), 9, "second OFFSET");
    check_error(with_line(9, "<del>"), 13, "has no CHANNELS");
    check_error(with_line(12, "      CHANNELS 1 Xrotation"), 12, "End Site has no CHANNELS");
    check_error(with_line(18, "Frame Time: 0"), 18, "must be positive");
    check_error(with_line(16, "ROOT Other"), 16, "only one ROOT");
  }
}

TEST_CASE("deep nesting is read without recursion and bounded", "[sim][bvh]") {
  auto nested = [](int depth) {
    std::ostringstream o;
    o << "HIERARCHY\nROOT j0\n{\nOFFSET 0 0 0\nCHANNELS 1 Xposition\n";
    for (int i = 1; i < depth; ++i) o << "JOINT j" << i << "\n{\nOFFSET 0 1 0\nCHANNELS 0\n";
    for (int i = 0; i < depth; ++i) o << "}\n";
    o << "MOTION\nFrames: 1\nFrame Time: 0.1\n7\n";
    return o.str();
  };
  const BvhSkeleton s = read_bvh(nested(1000));
  CHECK(s.joints.size() == 1000);
  CHECK(s.joints[999].parent == 998);
  const evo::ParseError e = error_of(nested(100000));
  CHECK(e.message().find("nested deeper than 1000") != std::string::npos);
  CHECK(e.line() == 6 + 4 * 999);  // the JOINT keyword of j1000, the 1001st joint
}

TEST_CASE("Euler angles and quaternions round-trip in every channel order", "[sim][bvh]") {
  constexpr double kPi = std::numbers::pi;
  const char* orders[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
  auto qmul = [](const Quat& a, const Quat& b) {
    return Quat{a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
                a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
  };
  auto axis = [](char c) { return c == 'X' ? Vec3{1, 0, 0} : c == 'Y' ? Vec3{0, 1, 0} : Vec3{0, 0, 1}; };
  auto close = [](const Quat& a, const Quat& b, double tol) {
    const double d = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;  // q and -q are one rotation
    return std::fabs(std::fabs(d) - 1.0) < tol;
  };
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> outer(-179.0, 179.0), middle(-89.0, 89.0), unit(-1.0, 1.0);
  for (const char* o : orders) {
    INFO(o);
    for (int k = 0; k < 500; ++k) {
      const double e[3] = {outer(rng), middle(rng), outer(rng)};
      const Quat q = bvh_euler_to_quat(o, e);
      // The BVH composition: R = R_o0(e0) R_o1(e1) R_o2(e2).
      const Quat want = qmul(qmul(axis_angle(axis(o[0]), e[0] * kPi / 180), axis_angle(axis(o[1]), e[1] * kPi / 180)),
                             axis_angle(axis(o[2]), e[2] * kPi / 180));
      REQUIRE(close(q, want, 1e-14));
      double back[3];
      bvh_quat_to_euler(q, o, back);
      for (int i = 0; i < 3; ++i) REQUIRE(back[i] == Approx(e[i]).margin(1e-9));
      // Any quaternion (not unit, either sign) -> angles -> the same rotation.
      const Quat r{unit(rng), unit(rng), unit(rng), unit(rng)};
      bvh_quat_to_euler(r, o, back);
      REQUIRE(back[1] >= -90.0);
      REQUIRE(back[1] <= 90.0);
      const double n = std::sqrt(r.w * r.w + r.x * r.x + r.y * r.y + r.z * r.z);
      REQUIRE(close(bvh_euler_to_quat(o, back), Quat{r.w / n, r.x / n, r.y / n, r.z / n}, 1e-12));
    }
    // Gimbal lock: the middle angle at +-90 still gives the same rotation back.
    for (double mid : {90.0, -90.0}) {
      const double e[3] = {40.0, mid, -25.0};
      const Quat q = bvh_euler_to_quat(o, e);
      double back[3];
      bvh_quat_to_euler(q, o, back);
      CHECK(std::fabs(back[1]) == Approx(90.0).margin(1e-6));
      CHECK(close(bvh_euler_to_quat(o, back), q, 1e-12));
    }
  }
  // A hand-checked value: Zrotation 90 turns +X into +Y.
  const double z90[3] = {90, 0, 0};
  const Quat q = bvh_euler_to_quat("ZXY", z90);
  CHECK(q.w == Approx(std::sqrt(0.5)));
  CHECK(q.z == Approx(std::sqrt(0.5)));
  CHECK(q.x == Approx(0).margin(1e-15));
  CHECK_THROWS_AS(bvh_euler_to_quat("ZXX", z90), evo::UsageError);
  CHECK_THROWS_AS(bvh_euler_to_quat("ZX", z90), evo::UsageError);
}
