// Path files: a repeated path given as rows, either the end point's waypoints (t, x, y, z) or the
// joints' own trajectory (t, q_1, ..., q_N), made C² by a periodic cubic spline
// (periodic_spline.hpp). `task.shape = "FILE.csv"` names one (docs/model.md, Path files).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "rct/task/periodic_spline.hpp"

namespace rct {

/// What the rows give: the end point's position in the base frame [m], or the joint angles [rad].
enum class PathFileKind { kWaypoints, kJoints };

/// A path file read and checked: rows from t = 0 strictly increasing in time, the last row back
/// at the first row's point at t = P, the cycle's length.
struct PathFile {
  std::string origin;  ///< the file's name as given
  PathFileKind kind = PathFileKind::kWaypoints;
  int header_line = 0;
  std::vector<int> lines;  ///< each row's line in the file (from 1)
  PeriodicSpline spline;

  /// "path.csv lines 7-8": the rows either side of t (wrapped into the cycle), for messages.
  std::string rows_at(double t_s) const;
};

/// The file's text, read from `origin`: comment lines (#) and blank lines skipped; a header
/// "t,x,y,z" or "t,q_1,...,q_N"; then at least 3 rows of as many finite numbers. Throws
/// std::invalid_argument "origin:line: why" (a bad cell, t not increasing, the first t not 0, the
/// last row not back at the first's point within 1e-9, rows closer than 1/16384 of the cycle,
/// a spline that swings beyond the rows' range by more than its width).
PathFile parse_path_file(const std::string& text, const std::string& origin);

/// The path file at `path` (relative to the current directory). Throws std::invalid_argument
/// naming it when it cannot be read or parse_path_file refuses it.
std::shared_ptr<const PathFile> read_path_file(const std::string& path);

/// Whether two path files give the same path (kind, knots and values; not their names).
bool same_path_file(const PathFile& a, const PathFile& b);

}  // namespace rct
