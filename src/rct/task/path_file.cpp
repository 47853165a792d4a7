#include "rct/task/path_file.hpp"

#include <algorithm>
#include <cmath>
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
      continue;
    }
    if (cells.size() != header.size())
      fail(origin, number,
           std::to_string(cells.size()) + " values; the header has " +
               std::to_string(header.size()));
    if (rows.size() == kMaxRows)
      fail(origin, number, "more than " + std::to_string(kMaxRows) + " rows");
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
    if (t.empty() && row[0] != 0.0)
      fail(origin, number,
           "the first row's t is " + format_double(row[0]) + "; a cycle starts at t = 0");
    if (!t.empty() && !(row[0] >= t.back() + kMinStep_s))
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
             " rows; a path needs at least 3 (the last back at the "
             "first's point)");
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
  try {
    return PathFile{origin, kind, lines, PeriodicSpline(std::move(t), std::move(y))};
  } catch (const std::invalid_argument& e) {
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

bool same_path_file(const PathFile& a, const PathFile& b) {
  return a.kind == b.kind && a.spline.knots() == b.spline.knots() &&
         a.spline.values().rows() == b.spline.values().rows() &&
         a.spline.values().cols() == b.spline.values().cols() &&
         a.spline.values() == b.spline.values();
}

}  // namespace rct
