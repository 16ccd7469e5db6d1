// The Pinocchio side of `cargo xtask bench-compare dynamics`: times the calls that
// crates/dynamics/benches/dynamics.rs times, on the same robot and the same 16 states (cycled, one
// per call, as criterion's side does), and prints `dynamics/<call>/<robot>/pinocchio <median ns>`.
//
// Usage: pinocchio_dynamics ROBOT MODEL.txt STATES.txt
//   MODEL.txt  the model as a Pinocchio text archive (`Model.saveToText`, written by
//              xtask/compare/dynamics_models.py from the URDF). This program does not link
//              Pinocchio's URDF parser library, whose prebuilt code and this program's
//              -march=native Eigen disagree on memory layout; it uses Pinocchio's headers only.
//   STATES.txt `nq nv count`, then per state four lines: q, v, a, tau.
//
// The derivatives are computeRNEADerivatives, computeABADerivatives,
// computeGeneralizedGravityDerivatives, computeForwardKinematicsDerivatives with
// getFrameAccelerationDerivatives (a frame on the last joint, LOCAL) and
// computeCentroidalDynamicsDerivatives.
//
// For CRBA and ABA, Pinocchio offers a LOCAL (default) and a WORLD convention; both are timed
// and the faster is the reference. CRBA fills the upper triangle only (linkwork fills both).

#include <cstdio>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include "pinocchio/algorithm/aba-derivatives.hpp"
#include "pinocchio/algorithm/centroidal-derivatives.hpp"
#include "pinocchio/algorithm/frames-derivatives.hpp"
#include "pinocchio/algorithm/kinematics-derivatives.hpp"
#include "pinocchio/algorithm/aba.hpp"
#include "pinocchio/algorithm/crba.hpp"
#include "pinocchio/algorithm/kinematics.hpp"
#include "pinocchio/algorithm/rnea-derivatives.hpp"
#include "pinocchio/algorithm/rnea.hpp"
#include "pinocchio/multibody.hpp"
#include "pinocchio/serialization.hpp"

#include "timer.hpp"

namespace {

using timer::clobber;
using timer::median_ns;

struct State {
  Eigen::VectorXd q, v, a, tau;
};

std::vector<State> read_states(const std::string &path, int nq, int nv) {
  std::ifstream in(path);
  int file_nq = 0, file_nv = 0, count = 0;
  if (!(in >> file_nq >> file_nv >> count) || file_nq != nq || file_nv != nv || count <= 0) {
    throw std::runtime_error(path + ": header does not match the model (nq " + std::to_string(nq) +
                             ", nv " + std::to_string(nv) + ")");
  }
  std::vector<State> states(count);
  const auto read = [&](Eigen::VectorXd &x, int n) {
    x.resize(n);
    for (int i = 0; i < n; ++i) {
      if (!(in >> x[i])) {
        throw std::runtime_error(path + ": too few numbers");
      }
    }
  };
  for (auto &s : states) {
    read(s.q, nq);
    read(s.v, nv);
    read(s.a, nv);
    read(s.tau, nv);
  }
  return states;
}

int run(int argc, char **argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s ROBOT MODEL.txt STATES.txt\n", argv[0]);
    return 2;
  }
  const std::string robot = argv[1];
  pinocchio::Model model;
  model.loadFromText(argv[2]);
  const std::vector<State> states = read_states(argv[3], model.nq, model.nv);
  pinocchio::Data data(model);

  // The first state's torques, for a reader to compare with linkwork's.
  pinocchio::rnea(model, data, states[0].q, states[0].v, states[0].a);
  std::fprintf(stderr, "%s: nq = %d, nv = %d, |rnea(state 0)| = %.12g\n", robot.c_str(), model.nq,
               model.nv, data.tau.norm());

  size_t next = 0;
  const auto state = [&]() -> const State & {
    const State &s = states[next];
    next = (next + 1) % states.size();
    return s;
  };
  const auto report = [&](const char *call, double ns) {
    std::printf("dynamics/%s/%s/pinocchio %.3f\n", call, robot.c_str(), ns);
    std::fflush(stdout);
  };
  const auto time = [&](auto &&call, auto &&read) {
    return median_ns(
        [&] {
          const State &s = state();
          clobber(&s);
          call(s);
          clobber(&data);
        },
        read);
  };
  const auto tau0 = [&] { return data.tau[0]; };
  const auto ddq0 = [&] { return data.ddq[0]; };
  const auto m0 = [&] { return data.M(0, model.nv - 1); };

  report("rnea", time([&](const State &s) { pinocchio::rnea(model, data, s.q, s.v, s.a); }, tau0));
  report("nle", time([&](const State &s) { pinocchio::nonLinearEffects(model, data, s.q, s.v); },
                     [&] { return data.nle[0]; }));
  report("gravity",
         time([&](const State &s) { pinocchio::computeGeneralizedGravity(model, data, s.q); },
              [&] { return data.g[0]; }));
  const double crba_local = time(
      [&](const State &s) { pinocchio::crba(model, data, s.q, pinocchio::Convention::LOCAL); }, m0);
  const double crba_world = time(
      [&](const State &s) { pinocchio::crba(model, data, s.q, pinocchio::Convention::WORLD); }, m0);
  std::fprintf(stderr, "%s: crba LOCAL %.1f ns, WORLD %.1f ns\n", robot.c_str(), crba_local,
               crba_world);
  report("crba", std::min(crba_local, crba_world));
  const double aba_local = time(
      [&](const State &s) {
        pinocchio::aba(model, data, s.q, s.v, s.tau, pinocchio::Convention::LOCAL);
      },
      ddq0);
  const double aba_world = time(
      [&](const State &s) {
        pinocchio::aba(model, data, s.q, s.v, s.tau, pinocchio::Convention::WORLD);
      },
      ddq0);
  std::fprintf(stderr, "%s: aba LOCAL %.1f ns, WORLD %.1f ns\n", robot.c_str(), aba_local,
               aba_world);
  report("aba", std::min(aba_local, aba_world));
  report("minv", time([&](const State &s) { pinocchio::computeMinverse(model, data, s.q); },
                      [&] { return data.Minv(0, model.nv - 1); }));
  report("fk", time([&](const State &s) { pinocchio::forwardKinematics(model, data, s.q); },
                    [&] { return data.oMi.back().translation()[0]; }));
  // The analytical derivatives: RNEA's fill dtau_dq, dtau_dv and M (upper triangle); ABA's fill
  // ddq_dq, ddq_dv and Minv.
  report("rnea_derivatives",
         time([&](const State &s) { pinocchio::computeRNEADerivatives(model, data, s.q, s.v, s.a); },
              [&] { return data.dtau_dq(0, model.nv - 1); }));
  report("aba_derivatives",
         time([&](const State &s) {
                pinocchio::computeABADerivatives(model, data, s.q, s.v, s.tau);
              },
              [&] { return data.ddq_dq(0, model.nv - 1); }));
  Eigen::MatrixXd dg_dq = Eigen::MatrixXd::Zero(model.nv, model.nv);
  report("gravity_derivatives",
         time([&](const State &s) {
                pinocchio::computeGeneralizedGravityDerivatives(model, data, s.q, dg_dq);
              },
              [&] { return dg_dq(0, model.nv - 1); }));
  // The kinematics derivatives of a frame on the last joint (LOCAL), and the centroidal ones.
  pinocchio::FrameIndex frame = 0;
  for (pinocchio::FrameIndex f = 0; f < model.frames.size(); ++f) {
    if (model.frames[f].parentJoint == (pinocchio::JointIndex)(model.njoints - 1)) {
      frame = f;
      break;
    }
  }
  using Matrix6x = pinocchio::Data::Matrix6x;
  Matrix6x v_dq = Matrix6x::Zero(6, model.nv), a_dq = v_dq, a_dv = v_dq, a_da = v_dq;
  report("frame_derivatives",
         time([&](const State &s) {
                pinocchio::computeForwardKinematicsDerivatives(model, data, s.q, s.v, s.a);
                pinocchio::getFrameAccelerationDerivatives(model, data, frame, pinocchio::LOCAL,
                                                           v_dq, a_dq, a_dv, a_da);
              },
              [&] { return a_dq(0, 0); }));
  Matrix6x dh_dq = v_dq, dhdot_dq = v_dq, dhdot_dv = v_dq, dhdot_da = v_dq;
  report("centroidal_derivatives",
         time([&](const State &s) {
                pinocchio::computeCentroidalDynamicsDerivatives(model, data, s.q, s.v, s.a, dh_dq,
                                                               dhdot_dq, dhdot_dv, dhdot_da);
              },
              [&] { return dhdot_dq(0, 0); }));
  return 0;
}

} // namespace

int main(int argc, char **argv) { return timer::guarded_main("pinocchio_dynamics", run, argc, argv); }
