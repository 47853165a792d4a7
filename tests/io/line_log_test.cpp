// The whole-line append file under sweep shards and calibration journals: a torn last line is
// dropped, a torn header rewritten, another file refused rather than wiped, and a second writer
// refused while the first holds the file.
#include "rct/io/line_log.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "rct/io/atomic_file.hpp"
#include "test_util.hpp"

namespace rct {
namespace {

const std::string kHeader = "a,b\n";

TEST(LineLog, KeepsWholeLinesAndDropsATornTail) {
  const test::ScratchDir dir("line_log");
  const auto p = dir / "log.csv";
  {
    LineLog log(p, kHeader);
    EXPECT_EQ(log.kept(), "");
    log.append("1,2\n");
    log.append("3,4\n");
  }
  std::ofstream(p, std::ios::app) << "5,";  // a process killed mid-write
  {
    LineLog log(p, kHeader);
    EXPECT_EQ(log.kept(), "1,2\n3,4\n");
    log.append("5,6\n");
  }
  EXPECT_EQ(*read_text_file(p), "a,b\n1,2\n3,4\n5,6\n");
  std::ofstream(p, std::ios::trunc) << "a,";  // a torn header
  {
    LineLog log(p, kHeader);
    EXPECT_EQ(log.kept(), "");
  }
  EXPECT_EQ(*read_text_file(p), kHeader);
}

TEST(LineLog, RefusesAnotherFileAndASecondWriter) {
  const test::ScratchDir dir("line_log");
  const auto p = dir / "log.csv";
  for (const char* other : {"x\n", "x,y\n1,2\n", "zz"}) {
    std::ofstream(p, std::ios::trunc) << other;
    EXPECT_THROW(LineLog(p, kHeader), std::runtime_error) << other;
    EXPECT_EQ(*read_text_file(p), other);  // not wiped
  }
  std::filesystem::remove(p);
  LineLog first(p, kHeader);
  try {
    LineLog second(p, kHeader);
    FAIL() << "a second writer opened the file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("in use by another rct process"), std::string::npos)
        << e.what();
  }
  first.append("1,2\n");
  EXPECT_EQ(*read_text_file(p), "a,b\n1,2\n");
}

}  // namespace
}  // namespace rct
