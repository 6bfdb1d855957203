// The measured free-surface profiles (coupling/comparison/measured_profiles.hpp): the shipped Liu
// (1999) files read and interpolate to the table of benchmarks.md §3.5, and every defect of a data
// file is one line naming the file and the line.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "coupling/comparison/measured_profiles.hpp"

namespace isph {
namespace {

namespace fs = std::filesystem;
const fs::path data_dir = fs::path(ISPH_SOURCE_DIR) / "cases/liu1999_porous_dam_break/data";

fs::path liu_file(double t) {
  char b[32];
  std::snprintf(b, sizeof b, "liu1999_t%.1f.dat", t);
  return data_dir / b;
}

// benchmarks.md §3.5: η at the dam centre x = 0.445 m by linear interpolation of each file, given
// there to 0.1 mm (so 5e-5 m here).
TEST(MeasuredProfiles, TheLiuFilesInterpolateToTheGaugeColumnOfTheBenchmark) {
  const double table[] = {0.0255, 0.0704, 0.1032, 0.1239, 0.1310, 0.1335,
                          0.1345, 0.1319, 0.1270, 0.1270, 0.1209, 0.1191};
  const int points[] = {8, 23, 27, 32, 33, 37, 35, 35, 35, 32, 35, 36};  // data README
  for (int k = 0; k < 12; ++k) {
    const MeasuredProfile p = read_measured_profile(liu_file(0.2 * k), 0.2 * k);
    EXPECT_EQ(p.points.size(), static_cast<std::size_t>(points[k])) << p.file;
    EXPECT_NEAR(interpolate_profile(p, 0.445), table[k], 5e-5) << p.file;
  }
}

// t = 1.6 s steps back by 3.1 mm at the downstream face: read, in file order.
TEST(MeasuredProfiles, AStepBackWithinTheDigitisationNoiseIsAFace) {
  const MeasuredProfile p = read_measured_profile(liu_file(1.6), 1.6);
  bool step_back = false;
  for (std::size_t k = 1; k < p.points.size(); ++k) step_back |= p.points[k].x() < p.points[k - 1].x();
  EXPECT_TRUE(step_back);
  EXPECT_TRUE(std::isnan(interpolate_profile(p, p.points.front().x() - 0.01)));
}

std::string error_of(const std::string &text, const std::string &name) {
  const fs::path file = fs::temp_directory_path() / name;
  {
    std::ofstream out(file);
    out << text;
  }
  try {
    read_measured_profile(file, 0.0);
  } catch (const DataError &e) {
    fs::remove(file);
    return e.what();
  }
  fs::remove(file);
  return "no error";
}

TEST(MeasuredProfiles, EveryDefectIsOneLineNamingFileAndLine) {
  using testing::HasSubstr;
  const std::string header = "# x eta\n";
  const std::string missing = (fs::temp_directory_path() / "isph_no_such_profile.dat").string();
  try {
    read_measured_profile(missing, 0.0);
    ADD_FAILURE() << "a missing file was read";
  } catch (const DataError &e) {
    EXPECT_EQ(std::string(e.what()), missing + ": no such data file");
  }
  EXPECT_THAT(error_of("", "isph_empty.dat"), HasSubstr("isph_empty.dat: no data points"));
  EXPECT_THAT(error_of(header + "\n# only comments\n", "isph_comments.dat"), HasSubstr("isph_comments.dat: no data points"));
  EXPECT_THAT(error_of(header + "0.1 0.2\n0.08 0.2\n", "isph_unsorted.dat"),
              HasSubstr("isph_unsorted.dat:3: x = 0.08 m after 0.1 m"));
  EXPECT_THAT(error_of(header + "0.1 0.2\nzero 0.2\n", "isph_word.dat"), HasSubstr("isph_word.dat:3: expected two finite numbers"));
  EXPECT_THAT(error_of(header + "0.1 0.2 0.3\n", "isph_three.dat"), HasSubstr("isph_three.dat:2: expected two finite numbers"));
  EXPECT_THAT(error_of(header + "0.1\n", "isph_one.dat"), HasSubstr("isph_one.dat:2: expected"));
  EXPECT_THAT(error_of(header + "0.1 nan\n", "isph_nan.dat"), HasSubstr("isph_nan.dat:2: expected"));
  const std::string control = error_of(header + "0.1 0.2\x01\n", "isph_control.dat");
  EXPECT_THAT(control, HasSubstr("\\x01"));
  for (const std::string &m : {control, error_of(header + "a\rb 1\n", "isph_cr.dat")})
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

}  // namespace
}  // namespace isph
