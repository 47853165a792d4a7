// `rct model`: the plant's dynamics terms and end point at one state.
#include <iomanip>
#include <iostream>
#include <sstream>
#include <utility>
#include <vector>

#include "cli/commands.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"
#include "rct/robot/arm_terms.hpp"
#include "rct/robot_file/robot_file.hpp"

namespace rct::cli {

namespace {

struct ModelOptions {
  std::string q, qd, format = "csv", robot = kBuiltinRobot;
  bool no_motor = false;
  bool no_friction = false;
};

Eigen::VectorXd joint_values(const std::string& text, const std::string& what, int joints) {
  if (text.empty()) return Eigen::VectorXd::Zero(joints);  // --qd left out: at rest
  std::vector<double> v;
  try {
    v = parse_number_list(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(what + ": " + e.what() + " (in '" + text + "')");
  }
  if (int(v.size()) != joints)
    throw std::invalid_argument(what + ": expected " + std::to_string(joints) +
                                " comma-separated values (one per joint), got " +
                                std::to_string(v.size()));
  return Eigen::Map<const Eigen::VectorXd>(v.data(), joints);
}

// D's upper triangle by rows (D11, D12, ..., DNN), then C qd, G and f per joint, then x, y, z.
void run_model(const ModelOptions& o) {
  const ArmDescription arm = robot_description(o.robot);
  const int n = arm.joints();
  const ArmTerms t = arm_terms(arm, joint_values(o.q, "--q", n), joint_values(o.qd, "--qd", n),
                               !o.no_motor, !o.no_friction);
  std::vector<std::pair<std::string, double>> cells;
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j)
      cells.emplace_back("D" + std::to_string(i + 1) + std::to_string(j + 1), t.D(i, j));
  for (const auto& [name, v] :
       {std::pair{"Cqd", &t.Cqd}, std::pair{"G", &t.G}, std::pair{"F", &t.F}})
    for (int i = 0; i < n; ++i) cells.emplace_back(name + std::to_string(i + 1), (*v)[i]);
  for (int i = 0; i < 3; ++i) cells.emplace_back(std::string(1, char('x' + i)), t.x[i]);
  std::ostringstream out;
  if (o.format == "csv") {
    for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << cells[i].first;
    out << "\n";
    for (std::size_t i = 0; i < cells.size(); ++i)
      out << (i ? "," : "") << format_double(cells[i].second);
    out << "\n";
  } else {
    out << "{";
    for (std::size_t i = 0; i < cells.size(); ++i)
      out << (i ? ", " : "") << '"' << cells[i].first << "\": " << format_double(cells[i].second);
    out << "}\n";
  }
  std::cout << out.str();
}

}  // namespace

void add_model_command(CLI::App& app) {
  auto opts = std::make_shared<ModelOptions>();
  CLI::App* cmd = app.add_subcommand(
      "model",
      "Print the arm's D(q), C(q,qd)qd, G(q), friction f(qd) and end point position (the built-in "
      "PUMA's: its wrist centre), for an arm of any joint count N (one row; columns "
      "D11,D12,...,DNN "
      "(the upper triangle by rows), Cqd1..CqdN, G1..GN, F1..FN, x,y,z; SI units; for three joints "
      "D11,D12,D13,D22,D23,D33,Cqd1,Cqd2,Cqd3,G1,G2,G3,F1,F2,F3,x,y,z)");
  cmd->add_option("--q", opts->q, "joint angles q1,...,qN [rad]")->required();
  cmd->add_option("--qd", opts->qd, "joint velocities qd1,...,qdN [rad/s] (default: at rest)");
  cmd->add_option("--robot", opts->robot,
                  std::string("the arm: ") + kBuiltinRobot +
                      " (built in), a robot file or a URDF (.urdf) of 2 to 7 joints")
      ->capture_default_str();
  cmd->add_option("--format", opts->format, "output format")
      ->check(CLI::IsMember({"csv", "json"}))
      ->capture_default_str();
  cmd->add_flag("--no-motor", opts->no_motor, "leave the reflected rotor inertia Jm G^2 out of D");
  cmd->add_flag("--no-friction", opts->no_friction, "report zero friction");
  cmd->callback([opts] { run_model(*opts); });
}

}  // namespace rct::cli
