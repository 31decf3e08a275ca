// The bullet velocity chart (tools/post/single_layer_svg.h): the points land where the axes say,
// ti/tp are marked on the curve, projectile.csv is read by column name, bad input is an error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "single_layer_svg.h"

using weft::post::VelocityCurve;

namespace {

std::vector<std::pair<double, double>> polyline_points(const std::string& svg) {
  const std::regex re("class=\"velocity\"[^>]*points=\"([^\"]*)\"");
  std::smatch m;
  EXPECT_TRUE(std::regex_search(svg, m, re));
  std::vector<std::pair<double, double>> p;
  std::stringstream ss(m[1].str());
  std::string xy;
  while (ss >> xy) {
    const auto c = xy.find(',');
    p.emplace_back(std::stod(xy.substr(0, c)), std::stod(xy.substr(c + 1)));
  }
  return p;
}

}  // namespace

TEST(VelocitySvg, PointsFollowTheAxes) {
  VelocityCurve c;
  c.label = "FSk 0.1 <a & b>";
  c.t = {0.0, 10e-6, 20e-6, 30e-6};
  c.v = {300.0, 290.0, 280.0, 270.0};  // a straight line: equal pixel steps
  c.ti = 10e-6;
  c.tp = 25e-6;
  const std::string s = weft::post::velocity_svg({c}, "t");
  const auto p = polyline_points(s);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_DOUBLE_EQ(p[0].first, 70.0);  // t = 0 on the y axis
  const double dx = p[1].first - p[0].first, dy = p[1].second - p[0].second;
  EXPECT_GT(dx, 0.0);
  EXPECT_GT(dy, 0.0);  // the velocity falls: downwards on screen
  for (size_t i = 2; i < p.size(); ++i) {
    EXPECT_NEAR(p[i].first - p[i - 1].first, dx, 1e-3);
    EXPECT_NEAR(p[i].second - p[i - 1].second, dy, 1e-3);
  }
  // ti on the curve at the second point; tp half way between the third and the fourth.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(s, m, std::regex("class=\"ti\" cx=\"([^\"]*)\" cy=\"([^\"]*)\"")));
  EXPECT_NEAR(std::stod(m[1].str()), p[1].first, 1e-3);
  EXPECT_NEAR(std::stod(m[2].str()), p[1].second, 1e-3);
  ASSERT_TRUE(std::regex_search(s, m, std::regex("class=\"tp\" x=\"([^\"]*)\" y=\"([^\"]*)\"")));
  EXPECT_NEAR(std::stod(m[1].str()) + 4, 0.5 * (p[2].first + p[3].first), 1e-3);
  EXPECT_NEAR(std::stod(m[2].str()) + 4, 0.5 * (p[2].second + p[3].second), 1e-3);
  // The label is escaped XML.
  EXPECT_NE(s.find("FSk 0.1 &lt;a &amp; b&gt;"), std::string::npos);
  EXPECT_EQ(s.find("<a & b>"), std::string::npos);
}

TEST(VelocitySvg, NoMarkWithoutBreaksAndBadCurves) {
  VelocityCurve c;
  c.t = {0.0, 1e-6};
  c.v = {300.0, 300.0};  // constant: the axis still spans a range
  const std::string s = weft::post::velocity_svg({c}, "flat");
  EXPECT_EQ(s.find("class=\"ti\""), std::string::npos);
  EXPECT_EQ(s.find("class=\"tp\""), std::string::npos);
  EXPECT_EQ(polyline_points(s).size(), 2u);
  EXPECT_THROW(weft::post::velocity_svg({}, "x"), std::invalid_argument);
  VelocityCurve one;
  one.t = {0.0};
  one.v = {1.0};
  EXPECT_THROW(weft::post::velocity_svg({one}, "x"), std::invalid_argument);
}

TEST(VelocitySvg, ReadsProjectileCsvByColumnName) {
  const auto dir = std::filesystem::temp_directory_path() / "weft_test_velocity_svg";
  std::filesystem::create_directories(dir);
  const auto f = (dir / "projectile.csv").string();
  {
    std::ofstream o(f);
    o << "time,velocity,displacement\n0,300,0\n1e-6,299.5,3e-4\n";
  }
  const auto c = weft::post::read_projectile_csv(f, "x");
  ASSERT_EQ(c.t.size(), 2u);
  EXPECT_DOUBLE_EQ(c.t[1], 1e-6);
  EXPECT_DOUBLE_EQ(c.v[1], 299.5);
  {
    std::ofstream o(f);
    o << "time,velocity\n0,300\n1e-6,abc\n";
  }
  try {
    weft::post::read_projectile_csv(f, "x");
    FAIL() << "bad number accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("projectile.csv:3"), std::string::npos) << e.what();
  }
  {
    std::ofstream o(f);
    o << "t,v\n0,300\n";
  }
  EXPECT_THROW(weft::post::read_projectile_csv(f, "x"), std::runtime_error);
  std::filesystem::remove_all(dir);
}
