// ./vsnav bench spherical: the Appendix C camera cases and Fig. 3.19/3.20 (6-DOF spherical
// IBVS, conventional vs modified frame), and the §3.6.4 mobile-robot laws and switching
// scheme, written as CSV files (error and velocity curves) for tools/plot_spherical.py,
// with a smoothness figure per case on stdout. Prints figures; asserts nothing.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "vs_nav_control/spherical.h"
#include "vs_nav_obstacles/collision.h"
#include "vs_nav_common/cli.h"

namespace cli = vs_nav_common::cli;

using namespace vs_nav_control;
using namespace vs_nav_control::spherical;

namespace {

void writeCamera(const std::string& file, const CameraSimulation& s, double dt) {
  std::ofstream f(file);
  f << "t,e_norm";
  for (std::size_t i = 0; i < s.errors.front().size(); ++i) f << ",e" << i;
  f << ",vx,vy,vz,wx,wy,wz,cx,cy,cz\n";
  for (std::size_t k = 0; k < s.errors.size(); ++k) {
    f << k * dt << "," << s.errors[k].norm();
    for (Eigen::Index i = 0; i < s.errors[k].size(); ++i) f << "," << s.errors[k](i);
    for (int i = 0; i < 6; ++i) f << "," << s.twists[k](i);
    for (int i = 0; i < 3; ++i) f << "," << s.positions[k](i);
    f << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string out = ".";
  cli::Command cmd("spherical_cases", "[OUT_DIR]",
                   "Spherical IBVS (sec. 3.6): the Appendix C camera cases, conventional vs modified frame, the mobile-robot\n"
                   "laws and the switching scheme; CSVs into OUT_DIR (tools/plot_spherical.py plots them).");
  cmd.add()("out", cli::po::value(&out)->default_value(out), "the folder for the CSVs");
  cmd.positional("out");
  cmd.parse(argc, argv);
  const std::vector<Vec3> pts = {Vec3(-1, 0, -1), Vec3(-1, 0, 1), Vec3(1, 0, 1), Vec3(1, 0, -1)};
  const Vec3 c_goal(0, 2.5, 0);
  const Mat3 R_goal = rxyz(M_PI / 2, 0, M_PI);
  struct Case {
    const char* name;
    const char* what;
    Vec3 c;
    Mat3 R;
    SphereFrame frame;
  };
  const Case cases[] = {
      {"C1_z_translation", "pure z translation (Fig. C.1)", Vec3(0, 8, 0), rxyz(M_PI / 2, 0, M_PI), SphereFrame::kConventional},
      {"C2_z_rotation", "pure z rotation by pi (Fig. C.2)", Vec3(0, 2.5, 0), rxyz(M_PI / 2, 0, 0), SphereFrame::kConventional},
      {"C3_z_both", "z translation and rotation (Fig. C.3)", Vec3(0, 8, 0), rxyz(M_PI / 2, 0, 0), SphereFrame::kConventional},
      {"C4_x_translation", "pure x translation (Fig. C.4)", Vec3(2, 2.5, 0), rxyz(M_PI / 2, 0, M_PI), SphereFrame::kConventional},
      {"C5_x_rotation", "pure x rotation by pi/2 (Fig. C.5)", Vec3(0, 2.5, 0), rxyz(0, 0, M_PI), SphereFrame::kConventional},
      {"C7_x_both", "x translation and rotation (Fig. C.7)", Vec3(2, 2.5, 0), rxyz(0, 0, M_PI), SphereFrame::kConventional},
      {"F19_conventional", "Fig. 3.19: conventional frame", Vec3(2, 2.5, 0), rxyz(0, 0, M_PI), SphereFrame::kConventional},
      {"F20_modified", "Fig. 3.20: modified frame", Vec3(2, 2.5, 0), rxyz(0, 0, M_PI), SphereFrame::kModified},
  };
  const double dt = 0.02, lambda = 0.5;
  std::printf("spherical IBVS, 6-DOF camera (lambda %.1f, dt %.2f s, 20 s): case | final |e| | peak |v| | peak |w| | velocity total variation\n",
              lambda, dt);
  for (const auto& c : cases) {
    const auto s = simulateCamera(pts, c.c, c.R, c_goal, R_goal, c.frame, lambda, dt, 1000);
    double pv = 0, pw = 0, tv = 0;
    for (std::size_t k = 0; k < s.twists.size(); ++k) {
      pv = std::max(pv, s.twists[k].head<3>().norm());
      pw = std::max(pw, s.twists[k].tail<3>().norm());
      if (k) tv += (s.twists[k] - s.twists[k - 1]).norm();
    }
    std::printf("  %-18s %-40s %9.2e %7.3f %7.3f %8.3f\n", c.name, c.what, s.errors.back().norm(), pv, pw, tv);
    writeCamera(out + "/" + c.name + ".csv", s, dt);
  }
  // the mobile robot (§3.6.4) from (-2, 0.6, 0.2) in the goal frame, the poster 1.44 m ahead
  const auto goal = symmetricVirtualPoints(1.44, 0.279, 0.3675);
  const Eigen::VectorXd s_star = features(goal);
  const SphericalParams p;
  std::printf("\nmobile robot from (-2.0, 0.6, 11 deg), 4 virtual points 1.44 m ahead of the goal: law | final x y (m) heading (deg) | |e| start -> end | time (s)\n");
  for (int law = 0; law < 4; ++law) {
    const std::string name = law == 3 ? "switching" : toString(static_cast<SphericalLaw>(law));
    std::ofstream f(out + "/robot_" + name + ".csv");
    f << "t,x,y,theta,v,w,e_norm,step\n";
    Pose2D q{-2.0, 0.6, 0.2};
    SwitchingScheme sw(p, 0, 0);
    double e0 = -1, last = 1e9, t = 0;
    const double rdt = 0.05;
    for (; t < 120; t += rdt) {
      const auto seen = pointsFromRobotPose(goal, q, 0, 0);
      const double e = featureError(features(seen), s_star).norm();
      if (e0 < 0) e0 = e;
      if (law == 0 && e > last) break;  // §3.6.4.2: stop when the error grows
      last = e;
      Command c;
      bool done = false;
      if (law == 3) c = sw.compute(seen, s_star, q.theta, q.y, done);
      else c = robotCommand(static_cast<SphericalLaw>(law), seen, s_star, 0, 0, p);
      f << t << "," << q.x << "," << q.y << "," << q.theta << "," << c.v << "," << c.w << "," << e << ","
        << (law == 3 ? sw.step() : 0) << "\n";
      if (done) break;
      q = vs_nav_obstacles::unicycleStep(q, c.v, c.w, rdt);
    }
    std::printf("  %-16s %7.3f %7.3f %7.2f   %.3f -> %.4f   %5.1f\n", name.c_str(), q.x, q.y, q.theta * 180 / M_PI, e0,
                featureError(features(pointsFromRobotPose(goal, q, 0, 0)), s_star).norm(), t);
  }
  std::printf("\nCSV files in %s\n", out.c_str());
  return 0;
}
