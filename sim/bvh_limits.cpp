// The joint-limits sidecar for BVH creatures: (limits (default LO HI) (joint NAME (AXIS LO HI)...)...).
#include <string>

#include "sim/sim.hpp"

namespace evo::sim {

namespace {

[[noreturn]] void fail(const std::string& file, const Datum& d, const std::string& msg) {
  throw evo::ParseError(file, d.line, d.column, msg);
}

bool is_list_headed(const Datum& d, const char* head) {
  return d.kind == Datum::Kind::List && !d.items.empty() && d.items[0].kind == Datum::Kind::Symbol &&
         d.items[0].text == head;
}

// Reads "LO HI" at items[first], items[first + 1] (degrees within [-180, 180], lo <= hi).
void read_range(const std::string& file, const Datum& form, size_t first, double* lo, double* hi) {
  const std::string what = form.items[0].text;
  if (form.items.size() != first + 2) fail(file, form, "(" + what + " LO HI) needs exactly two numbers");
  for (size_t i = first; i < first + 2; ++i) {
    const Datum& n = form.items[i];
    if (n.kind != Datum::Kind::Number) fail(file, n, "expected a number of degrees in (" + what + " LO HI)");
    if (n.number < -180.0 || n.number > 180.0) fail(file, n, "degrees must lie in [-180, 180], got " + n.text);
  }
  *lo = form.items[first].number;
  *hi = form.items[first + 1].number;
  if (*lo > *hi) fail(file, form.items[first], "lower limit " + form.items[first].text + " above upper limit " +
                                                    form.items[first + 1].text);
}

}  // namespace

const JointLimits::Joint* JointLimits::find(std::string_view name) const {
  for (const Joint& j : joints)
    if (j.name == name) return &j;
  return nullptr;
}

JointLimits read_joint_limits(std::string_view text, const std::string& file) {
  ReadOptions opt;
  opt.file = file;
  const std::vector<Datum> data = read_data(text, opt);
  JointLimits out;
  out.file = file;
  if (data.empty()) throw evo::ParseError(file, 1, 1, "empty limits file: expected (limits ...)");
  const Datum& top = data[0];
  if (!is_list_headed(top, "limits")) fail(file, top, "expected (limits ...)");
  if (data.size() > 1) fail(file, data[1], "trailing data after (limits ...)");
  bool have_default = false;
  for (size_t i = 1; i < top.items.size(); ++i) {
    const Datum& f = top.items[i];
    if (is_list_headed(f, "default")) {
      if (have_default) fail(file, f, "second (default LO HI)");
      read_range(file, f, 1, &out.default_lo, &out.default_hi);
      have_default = true;
    } else if (is_list_headed(f, "joint")) {
      if (f.items.size() < 2 || f.items[1].kind == Datum::Kind::List || f.items[1].kind == Datum::Kind::Vector)
        fail(file, f, "expected (joint NAME (AXIS LO HI)...)");
      JointLimits::Joint j;
      j.name = f.items[1].text;
      j.line = f.line;
      j.column = f.column;
      if (out.find(j.name)) fail(file, f.items[1], "joint " + j.name + " listed twice");
      for (size_t k = 2; k < f.items.size(); ++k) {
        const Datum& r = f.items[k];
        if (r.kind != Datum::Kind::List || r.items.empty() || r.items[0].kind != Datum::Kind::Symbol)
          fail(file, r, "expected (AXIS LO HI) with AXIS x, y or z");
        const std::string& a = r.items[0].text;
        const int axis = a == "x" ? 0 : a == "y" ? 1 : a == "z" ? 2 : -1;
        if (axis < 0) fail(file, r.items[0], "unknown axis '" + a + "' (expected x, y or z)");
        for (const JointLimits::Range& seen : j.ranges)
          if (seen.axis == axis) fail(file, r, "axis " + a + " given twice for joint " + j.name);
        JointLimits::Range range;
        range.axis = axis;
        range.line = r.line;
        range.column = r.column;
        read_range(file, r, 1, &range.lo, &range.hi);
        j.ranges.push_back(range);
      }
      out.joints.push_back(std::move(j));
    } else if (is_list_headed(f, "strength")) {
      if (f.items.size() != 3 || f.items[1].kind == Datum::Kind::List || f.items[1].kind == Datum::Kind::Vector)
        fail(file, f, "expected (strength NAME NEWTON-METRES)");
      JointLimits::Strength st;
      st.name = f.items[1].text;
      st.line = f.line;
      st.column = f.column;
      for (const JointLimits::Strength& seen : out.strengths)
        if (seen.name == st.name) fail(file, f.items[1], "strength of " + st.name + " given twice");
      const Datum& n = f.items[2];
      if (n.kind != Datum::Kind::Number || !(n.number >= 0.0 && n.number <= 1e6))
        fail(file, n, "expected a torque limit in newton-metres within [0, 1e6] in (strength NAME N)");
      st.fmax = n.number;
      out.strengths.push_back(st);
    } else if (is_list_headed(f, "feet")) {
      if (out.has_feet) fail(file, f, "second (feet ...)");
      out.has_feet = true;
      out.feet_line = f.line;
      out.feet_column = f.column;
      for (size_t k = 1; k < f.items.size(); ++k) {
        const Datum& n = f.items[k];
        if (n.kind == Datum::Kind::List || n.kind == Datum::Kind::Vector || n.kind == Datum::Kind::Number) fail(file, n, "expected a joint name in (feet NAME...)");
        for (const std::string& seen : out.feet)
          if (seen == n.text) fail(file, n, "foot " + n.text + " listed twice");
        out.feet.push_back(n.text);
      }
    } else {
      const Datum& at = f.kind == Datum::Kind::List && !f.items.empty() ? f.items[0] : f;
      fail(file, at, "unknown form in (limits ...): expected (default LO HI), (joint NAME (AXIS LO HI)...), "
                     "(strength NAME N) or (feet NAME...)");
    }
  }
  return out;
}

JointLimits read_joint_limits_file(const std::string& path) { return read_joint_limits(evo::read_file(path), path); }

}  // namespace evo::sim
