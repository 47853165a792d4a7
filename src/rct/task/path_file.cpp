#include "rct/task/path_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"

namespace rct {

namespace {

// More rows than a path needs (a row per millisecond for 17 minutes); refused before the spline's
// system is built for it.
constexpr std::size_t kMaxRows = 1'000'000;
// The last row closes the path when it is this close to the first (metres or radians): text
// written with 9 decimals or more reads back within it.
constexpr double kClosure = 1e-9;
// Rows closer in time, or values or times beyond these, are not a path (a nanosecond apart, a
// kilometre away): refused before the spline's slopes could overflow.
constexpr double kMinStep_s = 1e-9, kMaxValue = 1e6, kMaxTime_s = 1e9;
// The task checks the path at up to 65536 points of a cycle, four in the shortest row interval:
// rows closer than 1/16384 of the cycle would leave some unchecked.
constexpr double kMaxRowsPerCycle = 16384;

std::vector<std::string> cells_of(const std::string& line) {
  std::vector<std::string> cells;
  std::size_t from = 0;
  for (;;) {
    const std::size_t comma = line.find(',', from);
    cells.push_back(trim(line.substr(from, comma - from)));
    if (comma == std::string::npos) return cells;
    from = comma + 1;
  }
}

[[noreturn]] void fail(const std::string& origin, int line, const std::string& why) {
  throw std::invalid_argument(origin + ":" + std::to_string(line) + ": " + why);
}

// The header names the kind: t,x,y,z or t,q_1..q_N (N >= 1; the arm's count is checked where the
// arm is known).
PathFileKind kind_of(const std::vector<std::string>& header, const std::string& origin, int line) {
  const auto expected = [&]() -> std::string {
    return "the header must be t,x,y,z (waypoints of the end point) or t,q_1,...,q_N (joint "
           "angles), not '" +
           [&] {
             std::string h;
             for (const std::string& c : header) h += (h.empty() ? "" : ",") + c;
             return h;
           }() +
           "'";
  };
  if (header.size() < 2 || header[0] != "t") fail(origin, line, expected());
  if (header == std::vector<std::string>{"t", "x", "y", "z"}) return PathFileKind::kWaypoints;
  for (std::size_t i = 1; i < header.size(); ++i)
    if (header[i] != "q_" + std::to_string(i)) fail(origin, line, expected());
  return PathFileKind::kJoints;
}

// One row's numbers: each finite, the values within kMaxValue and t within kMaxTime_s.
std::vector<double> row_values(const std::vector<std::string>& cells,
                               const std::vector<std::string>& header, const std::string& origin,
                               int number) {
  std::vector<double> row(cells.size());
  for (std::size_t c = 0; c < cells.size(); ++c) {
    try {
      row[c] = parse_finite(cells[c]);
    } catch (const std::invalid_argument& e) {
      fail(origin, number, header[c] + ": " + e.what());
    }
  }
  for (std::size_t c = 1; c < row.size(); ++c)
    if (!(std::abs(row[c]) <= kMaxValue))
      fail(origin, number,
           header[c] + ": " + format_double(row[c]) + " is beyond " + format_double(kMaxValue));
  if (!(row[0] <= kMaxTime_s))
    fail(origin, number,
         "t = " + format_double(row[0]) + " s is beyond " + format_double(kMaxTime_s) + " s");
  return row;
}

// Rows closer than the task's checks resolve (path_task.cpp: four points between every two rows,
// 65536 in a cycle at most).
void check_spacing(const std::vector<double>& t, const std::vector<int>& lines,
                   const std::string& origin) {
  const double period = t.back();
  for (std::size_t i = 0; i + 1 < t.size(); ++i)
    if (t[i + 1] - t[i] < period / kMaxRowsPerCycle)
      fail(origin, lines[i + 1],
           "t = " + format_double(t[i + 1]) + " is " + format_double(t[i + 1] - t[i]) +
               " s after the row before: rows must be 1/16384 of the cycle apart at least (" +
               format_double(period / kMaxRowsPerCycle) +
               " s), the task checks four points between every two");
}

// Rows unevenly spaced in time make the spline through them swing far beyond them (a row a
// millisecond after another, then two seconds to the next, sends it hundreds of radians out):
// refused when it leaves the rows' own range by more than the range's width.
void check_overshoot(const PathFile& f, const std::vector<std::string>& header) {
  const Eigen::MatrixXd& y = f.spline.values();
  for (int c = 0; c < f.spline.channels(); ++c) {
    const double lo = y.col(c).minCoeff(), hi = y.col(c).maxCoeff(), width = hi - lo;
    const PeriodicSpline::Range r = f.spline.range(c);
    const bool below = r.min<lo - width, above = r.max> hi + width;
    if (!below && !above) continue;
    const int i = below ? r.min_interval : r.max_interval;
    fail(f.origin, f.lines[std::size_t(i) + 1],
         header[std::size_t(c) + 1] + ": the spline from line " +
             std::to_string(f.lines[std::size_t(i)]) + " to this one swings to " +
             format_double(below ? r.min : r.max) + ", beyond the rows' own range [" +
             format_double(lo) + ", " + format_double(hi) +
             "] by more than its width: the rows are too unevenly spaced in time for a smooth "
             "path (space them more evenly, or add rows where the path turns)");
  }
}

}  // namespace

std::string PathFile::rows_at(double t_s) const {
  const int i = spline.interval(t_s);
  return origin + " lines " + std::to_string(lines[std::size_t(i)]) + "-" +
         std::to_string(lines[std::size_t(i) + 1]);
}

PathFile parse_path_file(const std::string& text, const std::string& origin) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  std::vector<std::string> header;
  int header_line = 0;
  PathFileKind kind = PathFileKind::kWaypoints;
  std::vector<double> t;
  std::vector<std::vector<double>> rows;
  std::vector<int> lines;
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string bare = trim(line);
    if (bare.empty() || bare.front() == '#') continue;
    std::vector<std::string> cells = cells_of(bare);
    if (header.empty()) {
      header = std::move(cells);
      kind = kind_of(header, origin, number);
      header_line = number;
      continue;
    }
    if (cells.size() != header.size())
      fail(origin, number,
           std::to_string(cells.size()) + " values; the header has " +
               std::to_string(header.size()));
    if (rows.size() == kMaxRows)
      fail(origin, number, "more than " + std::to_string(kMaxRows) + " rows");
    std::vector<double> row = row_values(cells, header, origin, number);
    if (t.empty() && row[0] != 0.0)
      fail(origin, number,
           "the first row's t is " + format_double(row[0]) + "; a cycle starts at t = 0");
    if (!t.empty() && !(row[0] - t.back() >= kMinStep_s))
      fail(origin, number,
           "t = " + format_double(row[0]) + " is not after the row before's " +
               format_double(t.back()) + " (t must increase, by 1e-9 s at least)");
    t.push_back(row[0]);
    rows.push_back(std::move(row));
    lines.push_back(number);
  }
  if (header.empty())
    fail(origin, std::max(number, 1), "no header (t,x,y,z or t,q_1,...,q_N) and no rows");
  if (rows.size() < 3)
    fail(origin, number,
         std::to_string(rows.size()) +
             " rows; a path needs at least 3 (the last back at the first's point)");
  Eigen::MatrixXd y(Eigen::Index(rows.size()), Eigen::Index(header.size() - 1));
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (std::size_t c = 1; c < header.size(); ++c)
      y(Eigen::Index(r), Eigen::Index(c - 1)) = rows[r][c];
  const Eigen::Index last = y.rows() - 1;
  const double gap = (y.row(last) - y.row(0)).cwiseAbs().maxCoeff();
  if (!(gap <= kClosure))
    fail(origin, lines.back(),
         "the last row must return to the first row's point, since the path repeats with the "
         "last row's t as its period; it is " +
             format_double(gap) + (kind == PathFileKind::kWaypoints ? " m" : " rad") + " away");
  y.row(last) = y.row(0);
  check_spacing(t, lines, origin);
  try {
    PathFile file{origin, kind, header_line, lines, PeriodicSpline(std::move(t), std::move(y))};
    check_overshoot(file, header);
    return file;
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).rfind(origin + ":", 0) == 0) throw;
    fail(origin, lines.back(), e.what());
  }
}

std::shared_ptr<const PathFile> read_path_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw std::invalid_argument("path file '" + path + "' is a directory");
  const auto text = read_text_file(path);
  if (!text)
    throw std::invalid_argument("cannot read path file '" + path +
                                "' (a CSV file's path, or circle or figure8)");
  return std::make_shared<const PathFile>(parse_path_file(*text, path));
}

// Bit for bit, as sampled_reference's same(): -0 and +0 are two paths to the IK's atan2.
bool same_path_file(const PathFile& a, const PathFile& b) {
  const auto same_bits = [](const double* x, const double* y, std::size_t n) {
    return std::memcmp(x, y, n * sizeof(double)) == 0;
  };
  const std::vector<double>&ta = a.spline.knots(), &tb = b.spline.knots();
  const Eigen::MatrixXd &ya = a.spline.values(), &yb = b.spline.values();
  return a.kind == b.kind && ta.size() == tb.size() && same_bits(ta.data(), tb.data(), ta.size()) &&
         ya.rows() == yb.rows() && ya.cols() == yb.cols() &&
         same_bits(ya.data(), yb.data(), std::size_t(ya.size()));
}

}  // namespace rct
