// `rct model`: the plant's dynamics terms and end point at one state.
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/parse.hpp"
#include "rct/io/atomic_file.hpp"
#include "rct/io/number_text.hpp"
#include "rct/robot/dynamics.hpp"
#include "rct/robot/puma560.hpp"
#include "rct/robot_file/robot_file.hpp"

namespace rct::cli {

namespace {

struct ModelOptions {
  std::string q, qd = "0,0,0", format = "csv", robot = kBuiltinRobot;
  bool no_motor = false;
  bool no_friction = false;
};

void run_model(const ModelOptions& o) {
  Chain3 chain = robot_arm(o.robot);
  chain.include_motor_inertia = !o.no_motor;
  chain.include_friction = !o.no_friction;
  const JointVec q = parse_joint_vector(o.q, "--q");
  const JointVec qd = parse_joint_vector(o.qd, "--qd");
  ChainFrames<kJoints> f;
  forward_kinematics(chain, q, f);
  const JointMat d = mass_matrix(chain, f);
  const JointVec c = coriolis_torque(chain, f, qd);
  const JointVec g = gravity_torque(chain, f);
  const JointVec fr = friction_torque(chain, qd);
  const Vec3 x = end_point(chain, f);

  const char* names[] = {"D11", "D12", "D13", "D22", "D23", "D33", "Cqd1", "Cqd2", "Cqd3",
                         "G1",  "G2",  "G3",  "F1",  "F2",  "F3",  "x",    "y",    "z"};
  const double values[] = {d(0, 0), d(0, 1), d(0, 2), d(1, 1), d(1, 2), d(2, 2), c[0], c[1], c[2],
                           g[0],    g[1],    g[2],    fr[0],   fr[1],   fr[2],   x[0], x[1], x[2]};
  std::ostringstream out;
  if (o.format == "csv") {
    for (int i = 0; i < 18; ++i) out << (i ? "," : "") << names[i];
    out << "\n";
    for (int i = 0; i < 18; ++i) out << (i ? "," : "") << format_double(values[i]);
    out << "\n";
  } else {
    out << "{";
    for (int i = 0; i < 18; ++i)
      out << (i ? ", " : "") << '"' << names[i] << "\": " << format_double(values[i]);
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
      "PUMA's: its wrist centre) (one row; columns "
      "D11,D12,D13,D22,D23,D33,Cqd1,Cqd2,Cqd3,G1,G2,G3,F1,F2,F3,x,y,z; SI units)");
  cmd->add_option("--q", opts->q, "joint angles q1,q2,q3 [rad]")->required();
  cmd->add_option("--qd", opts->qd, "joint velocities qd1,qd2,qd3 [rad/s]")->capture_default_str();
  cmd->add_option("--robot", opts->robot,
                  std::string("the arm: ") + kBuiltinRobot + " (built in) or a robot file")
      ->capture_default_str();
  cmd->add_option("--format", opts->format, "output format")
      ->check(CLI::IsMember({"csv", "json"}))
      ->capture_default_str();
  cmd->add_flag("--no-motor", opts->no_motor, "leave the reflected rotor inertia Jm G^2 out of D");
  cmd->add_flag("--no-friction", opts->no_friction, "report zero friction");
  cmd->callback([opts] { run_model(*opts); });
}

}  // namespace rct::cli
