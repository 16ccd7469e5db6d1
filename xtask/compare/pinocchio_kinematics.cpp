// The Pinocchio side of `cargo xtask bench-compare kinematics`: times the calls that
// crates/kinematics/benches/kinematics.rs times, on the same URDF file and configuration, and
// prints one line per call, `kinematics/<call>/<robot>/pinocchio <median ns>`, so that xtask can
// put them into the same table as criterion's medians.
//
// Usage: pinocchio_kinematics ROBOT URDF FRAME Q0 Q1 ...
//
// xtask compiles this file against the Pinocchio of target/oracle-venv (see xtask/src/compare.rs);
// it is not part of the Rust build.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "pinocchio/algorithm/frames.hpp"
#include "pinocchio/algorithm/jacobian.hpp"
#include "pinocchio/algorithm/kinematics.hpp"
#include "pinocchio/multibody.hpp"
#include "pinocchio/parsers/urdf.hpp"

#include "timer.hpp"

namespace {

using timer::clobber;
using timer::median_ns;

int run(int argc, char **argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: %s ROBOT URDF FRAME Q0 Q1 ...\n", argv[0]);
    return 2;
  }
  const std::string robot = argv[1];
  const std::string urdf = argv[2];
  const std::string frame = argv[3];

  // A fixed base, as linkwork's model of the same file: no root joint is passed.
  pinocchio::Model model;
  pinocchio::urdf::buildModel(urdf, model);

  // linkwork orders joints as Pinocchio does (ARCHITECTURE.md, "Joint order follows urdfdom"),
  // and these benchmark robots are serial chains of one-coordinate joints, so the configuration
  // of configurations.json is Pinocchio's q as it is. A different length means the two sides are
  // not looking at the same robot, and no timing would mean anything.
  const int given = argc - 4;
  if (model.nq != given || model.nv != given) {
    std::fprintf(stderr, "%s: %s has nq = %d and nv = %d, but %d coordinates were given\n",
                 robot.c_str(), urdf.c_str(), model.nq, model.nv, given);
    return 1;
  }
  Eigen::VectorXd q(given);
  for (int i = 0; i < given; ++i) {
    char *end = nullptr;
    q[i] = std::strtod(argv[4 + i], &end);
    if (end == argv[4 + i] || *end != '\0') {
      std::fprintf(stderr, "%s: q[%d] = \"%s\" is not a number\n", robot.c_str(), i, argv[4 + i]);
      return 2;
    }
  }
  if (!model.existFrame(frame)) {
    std::fprintf(stderr, "%s: %s has no frame \"%s\"\n", robot.c_str(), urdf.c_str(),
                 frame.c_str());
    return 1;
  }
  const pinocchio::FrameIndex tool = model.getFrameId(frame);

  pinocchio::Data data(model);
  pinocchio::Data::Matrix6x J = pinocchio::Data::Matrix6x::Zero(6, model.nv);

  // The tool position, for a reader to compare with linkwork's: a wrong model would show here.
  pinocchio::forwardKinematics(model, data, q);
  pinocchio::updateFramePlacements(model, data);
  const Eigen::Vector3d p = data.oMf[tool].translation();
  std::fprintf(stderr, "%s: %s position %.9f %.9f %.9f (nq = %d)\n", robot.c_str(), frame.c_str(),
               p[0], p[1], p[2], model.nq);

  const auto report = [&](const char *call, double ns) {
    std::printf("kinematics/%s/%s/pinocchio %.3f\n", call, robot.c_str(), ns);
    std::fflush(stdout);
  };
  report("fk", median_ns(
                   [&] {
                     clobber(q.data());
                     pinocchio::forwardKinematics(model, data, q);
                     clobber(&data);
                   },
                   [&] { return data.oMi.back().translation()[0]; }));
  report("fk_frames", median_ns(
                          [&] {
                            clobber(q.data());
                            pinocchio::forwardKinematics(model, data, q);
                            pinocchio::updateFramePlacements(model, data);
                            clobber(&data);
                          },
                          [&] { return data.oMf[tool].translation()[0]; }));
  report("joint_jacobians", median_ns(
                                [&] {
                                  clobber(q.data());
                                  pinocchio::computeJointJacobians(model, data, q);
                                  clobber(&data);
                                },
                                [&] { return data.J(0, model.nv - 1); }));
  report("frame_jacobian",
         median_ns(
             [&] {
               clobber(q.data());
               pinocchio::computeFrameJacobian(model, data, q, tool,
                                               pinocchio::LOCAL_WORLD_ALIGNED, J);
               clobber(J.data());
             },
             [&] { return J(0, 0); }));
  return 0;
}

} // namespace

int main(int argc, char **argv) { return timer::guarded_main("pinocchio_kinematics", run, argc, argv); }
