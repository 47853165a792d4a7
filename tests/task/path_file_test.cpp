// Path files: the two kinds read, comments and blanks skipped, and each refusal naming its line.
#include "rct/task/path_file.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <string>

namespace rct {
namespace {

std::string refusal(const std::string& text) {
  try {
    parse_path_file(text, "p.csv");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(PathFile, ReadsWaypointsWithCommentsBlanksSpacesAndCrlf) {
  const PathFile f = parse_path_file(
      "# a triangle\n\nt, x, y, z\r\n0, 0.5, 0.1, 0.0\n1.5,0.6,0.1,0.1\n  2.0 ,0.5,0.2,0.1\n"
      "# closing\n3,0.5,0.1,0.0\n",
      "p.csv");
  EXPECT_EQ(f.kind, PathFileKind::kWaypoints);
  EXPECT_EQ(f.origin, "p.csv");
  EXPECT_EQ(f.lines, (std::vector<int>{4, 5, 6, 8}));
  EXPECT_EQ(f.spline.channels(), 3);
  EXPECT_EQ(f.spline.period(), 3.0);
  EXPECT_EQ(f.spline.values()(2, 1), 0.2);
  EXPECT_EQ(f.rows_at(1.7), "p.csv lines 5-6");
  EXPECT_EQ(f.rows_at(4.7), "p.csv lines 5-6");  // wrapped into the cycle
}

TEST(PathFile, ReadsJointAnglesAndSnapsAClosureWithinTolerance) {
  const PathFile f =
      parse_path_file("t,q_1,q_2\n0,0.1,0.2\n1,0.3,0.4\n2,0.1000000000001,0.2\n", "j.csv");
  EXPECT_EQ(f.kind, PathFileKind::kJoints);
  EXPECT_EQ(f.spline.channels(), 2);
  EXPECT_EQ(f.spline.values()(2, 0), 0.1);  // the last row is the first's point exactly
}

TEST(PathFile, RefusesEachBadInputNamingTheLine) {
  EXPECT_EQ(refusal(""), "p.csv:1: no header (t,x,y,z or t,q_1,...,q_N) and no rows");
  EXPECT_EQ(refusal("time,x,y,z\n"),
            "p.csv:1: the header must be t,x,y,z (waypoints of the end point) or t,q_1,...,q_N "
            "(joint angles), not 'time,x,y,z'");
  EXPECT_EQ(refusal("t,q_1,q_3\n").substr(0, 26), "p.csv:1: the header must b");
  EXPECT_EQ(refusal("t\n").substr(0, 26), "p.csv:1: the header must b");
  EXPECT_EQ(refusal("t,x,y,z\n0,1,2\n"), "p.csv:2: 3 values; the header has 4");
  EXPECT_EQ(refusal("t,x,y,z\n0,1,2,3\n1,1,abc,3\n"), "p.csv:3: y: 'abc' is not a finite number");
  EXPECT_EQ(refusal("t,x,y,z\n0,1,2,nan\n"), "p.csv:2: z: 'nan' is not a finite number");
  EXPECT_EQ(refusal("# c\nt,q_1\n0.5,1\n"),
            "p.csv:3: the first row's t is 0.5; a cycle starts at t = 0");
  EXPECT_EQ(refusal("t,q_1\n0,1\n2,1\n2,1\n"),
            "p.csv:4: t = 2 is not after the row before's 2 (t must increase, by 1e-9 s at least)");
  EXPECT_EQ(refusal("t,q_1\n0,1\n1e-12,1\n2,1\n").substr(0, 50),
            "p.csv:3: t = 1e-12 is not after the row before's 0");
  EXPECT_EQ(refusal("t,q_1\n0,1\n2e7,1\n2e7,1\n").substr(0, 48),
            "p.csv:4: t = 2e+07 is not after the row before's");
  EXPECT_EQ(refusal("t,q_1\n0,0\n1e-4,1\n4,0\n").substr(0, 60),
            "p.csv:3: t = 1e-04 is 1e-04 s after the row before: rows mus");
  const std::string swing = refusal("t,q_1\n0,0\n2,0\n2.001,0.6\n2.002,0\n4,0\n");
  EXPECT_TRUE(std::regex_search(
      swing,
      std::regex(R"(^p\.csv:\d: q_1: the spline from line \d to this one swings to -26\d\.\d+, )"
                 R"(beyond the rows' own range \[0, 0\.6\] by more than its width)")))
      << swing;
  EXPECT_EQ(refusal("t,x,y,z\n0,1,2,3e7\n"), "p.csv:2: z: 3e+07 is beyond 1e+06");
  EXPECT_EQ(refusal("t,q_1\n0,1\n2e9,1\n"), "p.csv:3: t = 2e+09 s is beyond 1e+09 s");
  EXPECT_EQ(refusal("t,q_1\n0,1\n1,2\n"),
            "p.csv:3: 2 rows; a path needs at least 3 (the last back at the first's point)");
  EXPECT_EQ(refusal("t,x,y,z\n0,0,0,0\n1,1,0,0\n2,0,0.01,0\n"),
            "p.csv:4: the last row must return to the first row's point, since the path repeats "
            "with the last row's t as its period; it is 0.01 m away");
  EXPECT_EQ(refusal("t,q_1\n0,0\n1,1\n2,6.283185307179586\n").substr(0, 45),
            "p.csv:4: the last row must return to the firs");
}

TEST(PathFile, SameContentUnderTwoNamesIsTheSamePath) {
  const std::string text = "t,q_1\n0,0\n1,1\n2,0\n";
  EXPECT_TRUE(same_path_file(parse_path_file(text, "a.csv"), parse_path_file(text, "b.csv")));
  EXPECT_FALSE(same_path_file(parse_path_file(text, "a.csv"),
                              parse_path_file("t,q_1\n0,0\n1,1.5\n2,0\n", "a.csv")));
  EXPECT_FALSE(same_path_file(parse_path_file(text, "a.csv"),
                              parse_path_file("t,q_1\n0,0\n1.5,1\n2,0\n", "a.csv")));
}

TEST(PathFile, ReadingNamesTheFileItCannotRead) {
  EXPECT_THROW(
      {
        try {
          read_path_file("/nonexistent/p.csv");
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("/nonexistent/p.csv"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  EXPECT_THROW(read_path_file("/"), std::invalid_argument);
}

}  // namespace
}  // namespace rct
