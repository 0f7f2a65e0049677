// The numpy package policy_gateway/python/egomi_openpi (what openpi trains with) against the
// C++ egomi_math (what the robot runs): cases are generated and evaluated with the C++
// relative.hpp / rot6d.hpp, written to a temporary JSON file, evaluated again by
// compare_with_cpp.py under /usr/bin/python3, and the results compared here to 1e-9
// (errors: the exact message). Random cases use a fixed seed, printed. Skipped when
// /usr/bin/python3 lacks numpy.
#include <stdlib.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "services/math/ee_vector.hpp"
#include "services/math/math_error.hpp"
#include "services/math/relative.hpp"
#include "services/math/rot6d.hpp"
#include "tests/unit/math/random_poses.hpp"

namespace egomi::math {
namespace {

using nlohmann::json;
using test_support::RandomPoses;

constexpr double kTolerance = 1e-9;
constexpr double kPi = std::numbers::pi;
constexpr uint64_t kSeed = 20261213;
const Rot6dLayout kLayouts[] = {Rot6dLayout::kColumns, Rot6dLayout::kRows};

// ---- JSON of vectors: non-finite values as strings (JSON has no NaN; numpy parses them).
json number(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

template <class Vec>
json row_json(const Vec& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(number(v(i)));
  return a;
}

json chunk_json(const Eigen::MatrixXd& c) {
  json a = json::array();
  for (Eigen::Index k = 0; k < c.rows(); ++k) a.push_back(row_json(c.row(k)));
  return a;
}

// ---- One case: the input given to Python and the C++ result (values or an error text).
struct Case {
  json input;
  json expected;      // array (state) or array of arrays (chunk); null when an error
  std::string error;  // the C++ MathError text, empty when no error
};

class CaseList {
 public:
  // Evaluates fn with C++; a MathError becomes the expected error text.
  void add(const std::string& name, Rot6dLayout layout, const std::string& op, json args,
           const std::function<json()>& fn) {
    Case c;
    c.input = std::move(args);
    c.input["name"] = name;
    c.input["layout"] = std::string(to_string(layout));
    c.input["op"] = op;
    try {
      c.expected = fn();
    } catch (const MathError& e) {
      c.error = e.what();
    }
    cases_.push_back(std::move(c));
  }
  const std::vector<Case>& cases() const { return cases_; }

 private:
  std::vector<Case> cases_;
};

// ---- Poses.
Eigen::Isometry3d make_pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

Eigen::Matrix3d rot(double angle_rad, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
}

Eigen::Matrix3d rz_deg(double yaw_deg) {
  return rot(yaw_deg * kPi / 180.0, Eigen::Vector3d::UnitZ());
}

// Scales and skews each rot6d of v (still decodable): both sides must Gram-Schmidt alike.
EeVector skew_rot6d(EeVector v, RandomPoses& rnd) {
  for (int start : {kLeftRot6d, kRightRot6d, kHeadRot6d}) {
    for (int i = start; i < start + 6; ++i) v(i) += rnd.uniform(-0.1, 0.1);
    v.segment<3>(start) *= rnd.uniform(0.5, 2.0);
    v.segment<3>(start + 3) *= rnd.uniform(0.5, 2.0);
  }
  return v;
}

EeChunk random_chunk(RandomPoses& rnd, int steps, Rot6dLayout layout, bool skew) {
  EeChunk c(steps, kEeDim);
  for (int k = 0; k < steps; ++k) {
    EeVector v = pack_ee(rnd.ee_sample(), layout);
    c.row(k) = (skew ? skew_rot6d(v, rnd) : v).transpose();
  }
  return c;
}

// A copy of c with entries (row, column) set to values.
struct Entry {
  int row;
  int col;
  double value;
};

EeChunk with_values(const EeChunk& c, const std::vector<Entry>& entries) {
  std::vector<double> data(c.data(), c.data() + c.size());  // row-major, as EeChunk
  for (const Entry& e : entries) data[static_cast<size_t>(e.row * kEeDim + e.col)] = e.value;
  return Eigen::Map<const EeChunk>(data.data(), c.rows(), kEeDim);
}

// ---- Case builders for the four packed functions.
void add_state_cases(CaseList& list, const std::string& name, Rot6dLayout layout,
                     const EeVector& v) {
  list.add(name + "/to_relative_state", layout, "to_relative_state", {{"state", row_json(v)}},
           [&] { return row_json(to_relative_input(v, layout)); });
  list.add(name + "/from_relative_state", layout, "from_relative_state", {{"state", row_json(v)}},
           [&] { return row_json(from_relative_input(v, layout)); });
}

void add_chunk_cases(CaseList& list, const std::string& name, Rot6dLayout layout,
                     const EeChunk& chunk, const EeVector& now) {
  const json args = {{"actions", chunk_json(chunk)}, {"state", row_json(now)}};
  list.add(name + "/actions_to_relative", layout, "actions_to_relative", args,
           [&] { return chunk_json(chunk_to_relative(chunk, now, layout)); });
  list.add(name + "/actions_to_absolute", layout, "actions_to_absolute", args,
           [&] { return chunk_json(chunk_to_absolute(chunk, now, layout)); });
}

// ---- Running Python.
class OpenpiModuleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/openpi_module_XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr) << "mkdtemp failed";
    dir_ = pattern;
    const int numpy = run("/usr/bin/python3 -c 'import numpy' 2>&1", nullptr);
    if (numpy != 0) GTEST_SKIP() << "/usr/bin/python3 lacks numpy (apt install python3-numpy)";
  }
  void TearDown() override {
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }

  // Runs a shell command; returns its exit status, its output in *output.
  static int run(const std::string& command, std::string* output) {
    FILE* pipe = popen(command.c_str(), "r");
    if (pipe == nullptr) return -1;
    char buffer[4096];
    size_t n = 0;
    while ((n = fread(buffer, 1, sizeof(buffer), pipe)) > 0) {
      if (output != nullptr) output->append(buffer, n);
    }
    const int status = pclose(pipe);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  // Writes the cases, runs compare_with_cpp.py on them, returns its results (one per case).
  std::vector<json> run_python(const CaseList& list) {
    json cases = json::array();
    for (const Case& c : list.cases()) cases.push_back(c.input);
    const std::string in_path = dir_ + "/cases.json";
    const std::string out_path = dir_ + "/results.json";
    std::ofstream(in_path) << json{{"cases", cases}}.dump();
    std::string output;
    const std::string command = std::string("PYTHONDONTWRITEBYTECODE=1 PYTHONPATH='") +
                                EGOMI_PY_PATH + "' /usr/bin/python3 '" + EGOMI_PY_COMPARE + "' '" +
                                in_path + "' '" + out_path + "' 2>&1";
    const int status = run(command, &output);
    EXPECT_EQ(status, 0) << command << "\n" << output;
    std::ifstream in(out_path);
    if (status != 0 || !in) return {};
    const json results = json::parse(in);
    EXPECT_EQ(results.at("results").size(), list.cases().size());
    return results.at("results").get<std::vector<json>>();
  }

  // Compares every Python result with the C++ one; returns how many cases were compared.
  size_t expect_match(const CaseList& list) {
    const std::vector<json> results = run_python(list);
    if (results.size() != list.cases().size()) return 0;
    for (size_t i = 0; i < results.size(); ++i) compare(list.cases()[i], results[i]);
    return results.size();
  }

  static void compare(const Case& c, const json& r) {
    SCOPED_TRACE(c.input.at("name").get<std::string>() + " (" +
                 c.input.at("layout").get<std::string>() + ")");
    if (!c.error.empty()) {
      ASSERT_TRUE(r.contains("error")) << "C++ rejected it (" << c.error << "), Python not";
      EXPECT_EQ(r.at("error").get<std::string>(), c.error);
      return;
    }
    ASSERT_FALSE(r.contains("error")) << "Python rejected it: " << r.at("error");
    const std::vector<double> want = flatten(c.expected);
    const std::vector<double> got = flatten(r.at("value"));
    ASSERT_EQ(got.size(), want.size());
    double worst = 0.0;
    for (size_t j = 0; j < want.size(); ++j) worst = std::max(worst, std::abs(got[j] - want[j]));
    EXPECT_LE(worst, kTolerance);
  }

  static std::vector<double> flatten(const json& j) {
    std::vector<double> out;
    std::function<void(const json&)> walk = [&](const json& x) {
      if (x.is_array()) {
        for (const json& e : x) walk(e);
      } else {
        out.push_back(x.get<double>());
      }
    };
    walk(j);
    return out;
  }

  std::string dir_;
};

TEST_F(OpenpiModuleTest, RandomPosesMatchCppInBothLayouts) {
  std::cout << "random cases: seed " << kSeed << "\n";
  SCOPED_TRACE("seed " + std::to_string(kSeed));
  RandomPoses rnd(kSeed);
  CaseList list;
  for (Rot6dLayout layout : kLayouts) {
    for (int i = 0; i < 100; ++i) {
      const bool skew = i % 2 == 1;  // half with scaled, skewed rot6d
      EeVector v = pack_ee(rnd.ee_sample(), layout);
      if (skew) v = skew_rot6d(v, rnd);
      add_state_cases(list, "random state " + std::to_string(i), layout, v);
    }
    for (int i = 0; i < 50; ++i) {
      const bool skew = i % 2 == 1;
      const int steps = i < 10 ? 40 : 5;  // some full 40-step chunks, many short ones
      EeVector now = pack_ee(rnd.ee_sample(), layout);
      if (skew) now = skew_rot6d(now, rnd);
      add_chunk_cases(list, "random chunk " + std::to_string(i), layout,
                      random_chunk(rnd, steps, layout, skew), now);
    }
    for (int i = 0; i < 50; ++i) {
      Vector6d v6;
      for (int j = 0; j < 6; ++j) v6(j) = rnd.uniform(-1.0, 1.0);
      list.add("random rot6d " + std::to_string(i), layout, "decode_rot6d", {{"v", row_json(v6)}},
               [&] {
                 const Eigen::Matrix3d R = decode_rot6d(v6, layout);
                 json rows = json::array();
                 for (int r = 0; r < 3; ++r) rows.push_back(row_json(R.row(r)));
                 return rows;
               });
    }
  }
  EXPECT_EQ(expect_match(list), 2u * (200 + 100 + 50));
}

TEST_F(OpenpiModuleTest, HandMadePosesMatchCpp) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const Eigen::Vector3d ones = Eigen::Vector3d::Ones();
  std::vector<std::pair<std::string, EeSample>> samples;
  samples.emplace_back("identity", EeSample{});
  EeSample wrap;  // yaws either side of +-180 deg
  wrap.X_WL = make_pose(rz_deg(179.0), {0.3, 0.2, 1.0});
  wrap.X_WR = make_pose(rz_deg(-179.0), {0.3, -0.2, 1.0});
  wrap.X_WH = make_pose(rz_deg(179.9), {0.0, 0.0, 1.5});
  wrap.grip_left = 1.0;
  samples.emplace_back("yaw wrap", wrap);
  EeSample opposite;  // hands with opposite headings (yaw 0 and 180 deg)
  opposite.X_WL = make_pose(rz_deg(0.0), {0.4, 0.3, 0.9});
  opposite.X_WR = make_pose(rz_deg(180.0), {0.4, -0.3, 0.9});
  opposite.X_WH = make_pose(rz_deg(90.0), {0.1, 0.0, 1.4});
  samples.emplace_back("opposite headings", opposite);
  EeSample head_origin;
  head_origin.X_WL = make_pose(rot(0.7, {1, 2, 3}), {0.5, 0.25, -0.1});
  head_origin.X_WR = make_pose(rot(-1.2, {0, 1, 1}), {0.45, -0.3, 0.05});
  head_origin.X_WH = make_pose(Eigen::Matrix3d::Identity(), zero);
  head_origin.grip_right = 0.5;
  samples.emplace_back("head at origin", head_origin);
  EeSample half_turns;
  half_turns.X_WL = make_pose(rot(kPi, Eigen::Vector3d::UnitX()), {0.3, 0.3, 1.0});
  half_turns.X_WR = make_pose(rot(kPi, Eigen::Vector3d::UnitY()), {0.3, -0.3, 1.0});
  half_turns.X_WH = make_pose(rot(kPi, ones), {0.0, 0.0, 1.6});
  samples.emplace_back("180 deg rotations", half_turns);
  EeSample half_yaw;
  half_yaw.X_WL = make_pose(rot(kPi, Eigen::Vector3d::UnitZ()), zero);
  half_yaw.X_WR = make_pose(rot(kPi, {1, -1, 0}), ones);
  half_yaw.X_WH = make_pose(rot(kPi, Eigen::Vector3d::UnitZ()), {0, 0, 1.5});
  samples.emplace_back("180 deg yaw", half_yaw);

  CaseList list;
  for (Rot6dLayout layout : kLayouts) {
    // A 40-step chunk whose yaws cross +-180 deg, and one made of the samples themselves.
    EeChunk crossing(40, kEeDim);
    for (int k = 0; k < 40; ++k) {
      EeSample s = wrap;
      s.X_WL.linear() = rz_deg(179.0 + 0.1 * k);
      s.X_WR.linear() = rz_deg(-179.0 - 0.1 * k);
      s.X_WH.linear() = rz_deg(179.9 + 0.01 * k);
      crossing.row(k) = pack_ee(s, layout).transpose();
    }
    EeChunk all(static_cast<Eigen::Index>(samples.size()), kEeDim);
    for (size_t k = 0; k < samples.size(); ++k) {
      all.row(static_cast<Eigen::Index>(k)) = pack_ee(samples[k].second, layout).transpose();
    }
    for (const auto& [name, s] : samples) {
      const EeVector v = pack_ee(s, layout);
      add_state_cases(list, name, layout, v);
      add_chunk_cases(list, "yaw-crossing chunk, now = " + name, layout, crossing, v);
      add_chunk_cases(list, "hand-made chunk, now = " + name, layout, all, v);
    }
  }
  EXPECT_EQ(expect_match(list), 2u * 6u * 6u);
}

TEST_F(OpenpiModuleTest, PythonRoundTripsGiveTheInput) {
  RandomPoses rnd(kSeed + 1);
  CaseList list;
  for (Rot6dLayout layout : kLayouts) {
    for (int i = 0; i < 50; ++i) {
      const EeVector v = pack_ee(rnd.ee_sample(), layout);
      list.add("state round trip " + std::to_string(i), layout, "state_round_trip",
               {{"state", row_json(v)}}, [&] { return row_json(v); });
      const EeChunk c = random_chunk(rnd, 40, layout, false);
      list.add("chunk round trip " + std::to_string(i), layout, "actions_round_trip",
               {{"actions", chunk_json(c)}, {"state", row_json(v)}}, [&] { return chunk_json(c); });
    }
  }
  EXPECT_EQ(expect_match(list), 2u * 100u);
}

TEST_F(OpenpiModuleTest, EntriesBeyond29AreUntouched) {
  RandomPoses rnd(kSeed + 2);
  CaseList list;
  for (Rot6dLayout layout : kLayouts) {
    // openpi pads to 32: three extra entries per row, random, must come back as they went.
    const EeVector v = pack_ee(rnd.ee_sample(), layout);
    Eigen::VectorXd padded(32);
    padded << v, rnd.uniform(-5.0, 5.0), rnd.uniform(-5.0, 5.0), rnd.uniform(-5.0, 5.0);
    list.add("padded state", layout, "to_relative_state", {{"state", row_json(padded)}}, [&] {
      Eigen::VectorXd want(32);
      want << to_relative_input(v, layout), padded.tail<3>();
      return row_json(want);
    });
    const EeChunk c = random_chunk(rnd, 40, layout, false);
    Eigen::MatrixXd padded_chunk(40, 32);
    padded_chunk.leftCols(kEeDim) = c;
    for (int k = 0; k < 40; ++k) {
      for (int j = kEeDim; j < 32; ++j) padded_chunk(k, j) = rnd.uniform(-5.0, 5.0);
    }
    list.add("padded chunk", layout, "actions_to_relative",
             {{"actions", chunk_json(padded_chunk)}, {"state", row_json(padded)}}, [&] {
               Eigen::MatrixXd want(40, 32);
               want << chunk_to_relative(c, v, layout), padded_chunk.rightCols(3);
               return chunk_json(want);
             });
  }
  EXPECT_EQ(expect_match(list), 4u);
}

TEST_F(OpenpiModuleTest, BadInputGivesTheCppErrorNamingTheIndex) {
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  RandomPoses rnd(kSeed + 3);
  CaseList list;
  for (Rot6dLayout layout : kLayouts) {
    const EeVector good = pack_ee(rnd.ee_sample(), layout);
    const EeChunk chunk = random_chunk(rnd, 40, layout, false);
    for (int index : {0, 7, 9, 19, 25, 28}) {
      EeVector bad = good;
      bad(index) = index == 7 ? kInf : kNan;
      add_state_cases(list, "non-finite state at " + std::to_string(index), layout, bad);
      add_chunk_cases(list, "non-finite now at " + std::to_string(index), layout, chunk, bad);
      // Row 3 and a later row 5 are bad: the first bad row is the one named.
      const EeChunk bad_chunk = with_values(chunk, {{3, index, kNan}, {5, 0, kNan}});
      add_chunk_cases(list, "non-finite chunk row 3 at " + std::to_string(index), layout, bad_chunk,
                      good);
    }
    EeVector zero_first = good;  // head rot6d a1 = 0
    zero_first.segment<3>(kHeadRot6d).setZero();
    add_state_cases(list, "head rot6d first vector zero", layout, zero_first);
    EeVector short_second = good;  // right rot6d a2 of length 1e-12
    short_second.segment<3>(kRightRot6d + 3) = Eigen::Vector3d(1e-12, 0, 0);
    add_state_cases(list, "right rot6d second vector short", layout, short_second);
    EeVector parallel = good;  // left rot6d a1, a2 both along x: |cross| exactly 0
    parallel.segment<6>(kLeftRot6d) << 2.0, 0.0, 0.0, 3.0, 0.0, 0.0;
    add_state_cases(list, "left rot6d parallel", layout, parallel);
    // A degenerate row 2 (right rot6d all zero) before a NaN row 4.
    std::vector<Entry> zeros = {{4, 1, kNan}};
    for (int i = kRightRot6d; i < kRightRot6d + 6; ++i) zeros.push_back({2, i, 0.0});
    const EeChunk degenerate_chunk = with_values(chunk, zeros);
    add_chunk_cases(list, "degenerate chunk row 2", layout, degenerate_chunk, good);
    add_chunk_cases(list, "degenerate now", layout, chunk, parallel);
  }
  for (const Case& c : list.cases()) {
    ASSERT_FALSE(c.error.empty()) << c.input.at("name") << ": C++ accepted a bad input";
  }
  EXPECT_EQ(expect_match(list), 2u * (6u * 6u + 3u * 2u + 4u));
}

}  // namespace
}  // namespace egomi::math
