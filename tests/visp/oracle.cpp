// visp_oracle: ViSP (Debian's 3.5.0) as an outside oracle for vs6d-sim's comparison tests
// (issue 32). Built by scripts/visp/build.sh; `visp_oracle --help` lists the subcommands.
//
// Every number is printed with %.17g. The servo tasks write CSV with a header line; lines
// starting with '#' are comments that give the task's parameters. ViSP itself prints to
// std::cout (e.g. vpRobot::saturateVelocities' "Excess velocity"), so std::cout is sent to
// stderr and the CSV goes through C stdio's stdout only.

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpPoint.h>
#include <visp3/core/vpPoseVector.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/core/vpVelocityTwistMatrix.h>
#include <visp3/robot/vpSimulatorCamera.h>
#include <visp3/visual_features/vpFeatureBuilder.h>
#include <visp3/visual_features/vpFeaturePoint.h>
#include <visp3/visual_features/vpFeatureThetaU.h>
#include <visp3/visual_features/vpFeatureTranslation.h>
#include <visp3/vs/vpServo.h>

#define ORACLE_STR2(x) #x
#define ORACLE_STR(x) ORACLE_STR2(x)
#define VISP_VERSION_STR ORACLE_STR(VISP_VERSION)

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

const char *HELP =
    "visp_oracle: ViSP VISP_VERSION_STR_PLACEHOLDER as an outside oracle for vs6d-sim (issue 32)\n"
    "\n"
    "  visp_oracle ibvs4pts --interaction current|desired|mean [--iters 150] [--ts 0.04]\n"
    "      ViSP's tutorial-ibvs-4pts task (tutorial/visual-servo/ibvs/tutorial-ibvs-4pts.cpp):\n"
    "      cdMo = (0,0,0.75; 0,0,0), cMo = (0.15,-0.1,1; 10deg,-10deg,50deg) as\n"
    "      vpHomogeneousMatrix(t, thetau), points (-0.1,-0.1,0) (0.1,-0.1,0) (0.1,0.1,0)\n"
    "      (-0.1,0.1,0), lambda 0.5, EYEINHAND_CAMERA, vpSimulatorCamera, Ts 0.040.\n"
    "  visp_oracle pbvs [--iters 200] [--ts 0.039999999105930328]\n"
    "      ViSP's example/robot-simulator/camera/servoSimu3D_cdMc_CamVelocity.cpp:\n"
    "      features vpFeatureTranslation(cdMc) and vpFeatureThetaU(cdRc) built from\n"
    "      cdMc = cdMo * cMo^-1; cMo = (0.1,0.2,2; 20deg,10deg,50deg), cdMo = (0,0,1; 0),\n"
    "      lambda 1, CURRENT, EYEINHAND_CAMERA; the example never sets the sampling time,\n"
    "      so Ts is vpRobotSimulator's default 0.040f (a float), and it runs 200 iterations.\n"
    "    Both print CSV: k,vx,vy,vz,wx,wy,wz,e2,tx,ty,tz,tux,tuy,tuz,sat\n"
    "      row k: the pose cMo (t in m, thetau in rad) at which iteration k's twist is\n"
    "      computed, that twist v_k (camera frame, task.computeControlLaw()), e2 =\n"
    "      task.getError().sumSquare(); sat = the scale vpSimulatorCamera::setVelocity\n"
    "      applied to v_k (1 = not saturated; limits 1 m/s and 90 deg/s per axis).\n"
    "  visp_oracle interaction   (reads stdin, one case a line; writes one line per line;\n"
    "                             blank and '#' lines are echoed as they are; no header)\n"
    "      point SIGN px py u0 v0 tx ty tz tux tuy tuz X Y Z\n"
    "          12 numbers, row-major 2x6: SIGN * diag(px,py) * L_point * cVf, where\n"
    "          cMf = vpHomogeneousMatrix(t, thetau rad) (camera from F), (X,Y,Z) is the point\n"
    "          in the camera frame, L_point = vpFeaturePoint(x=X/Z, y=Y/Z, Z).interaction(),\n"
    "          cVf = vpVelocityTwistMatrix(cMf). u0, v0 do not enter the matrix.\n"
    "      thetau SIGN cdRc|cRcd tx ty tz tux tuy tuz  ax ay az aux auy auz\n"
    "          18 numbers, row-major 3x6: SIGN * vpFeatureThetaU(REP).interaction() * cVf;\n"
    "          the first pose is c*Mc (for cdRc) or cMc* (for cRcd), the second is cMf.\n"
    "      translation SIGN cdMc|cMcd|cMo tx ty tz tux tuy tuz  ax ay az aux auy auz\n"
    "          18 numbers, row-major 3x6: SIGN * vpFeatureTranslation(REP).interaction() * cVf;\n"
    "          the first pose is c*Mc, cMc* or cMo (as REP names it), the second is cMf.\n"
    "      expmap vx vy vz wx wy wz dt\n"
    "          12 numbers: vpExponentialMap::direct(v, dt) as R row-major, then t.\n"
    "  visp_oracle --help\n";

[[noreturn]] void fail(const std::string &msg)
{
  std::fprintf(stderr, "visp_oracle: %s\n", msg.c_str());
  std::exit(2);
}

double parse_number(const std::string &tok, const std::string &what)
{
  errno = 0;
  char *end = nullptr;
  double x = std::strtod(tok.c_str(), &end);
  if (tok.empty() || end == nullptr || *end != '\0' || errno == ERANGE || !std::isfinite(x)) {
    throw std::runtime_error(what + ": '" + tok + "' is not a finite number");
  }
  return x;
}

void print_numbers(const std::vector<double> &xs)
{
  for (size_t i = 0; i < xs.size(); i++) {
    std::printf(i == 0 ? "%.17g" : ",%.17g", xs[i]);
  }
  std::printf("\n");
}

// The scale vpRobot::saturateVelocities applies inside vpSimulatorCamera::setVelocity
// (modules/robot/src/vpRobot.cpp), recomputed so the CSV can say when it is not 1.
double saturation_scale(const vpColVector &v, const vpRobot &robot)
{
  double scale = 1.0;
  for (unsigned int i = 0; i < 6; i++) {
    double vmax = i < 3 ? robot.getMaxTranslationVelocity() : robot.getMaxRotationVelocity();
    double vi = std::fabs(v[i]);
    if (vi > std::fabs(vmax) && std::fabs(vmax) / vi < scale) {
      scale = std::fabs(vmax) / vi;
    }
  }
  return scale;
}

struct Options {
  std::string interaction = "current";
  unsigned int iters = 0;
  double ts = 0.0;
  bool iters_set = false;
  bool ts_set = false;
};

Options parse_options(int argc, char **argv, bool want_interaction)
{
  Options o;
  bool interaction_set = false;
  for (int i = 2; i < argc; i++) {
    std::string a = argv[i];
    if (i + 1 >= argc) {
      fail("option " + a + " needs a value (see --help)");
    }
    std::string val = argv[++i];
    if (a == "--interaction" && want_interaction) {
      if (val != "current" && val != "desired" && val != "mean") {
        fail("--interaction must be current, desired or mean, not '" + val + "'");
      }
      o.interaction = val;
      interaction_set = true;
    } else if (a == "--iters") {
      char *end = nullptr;
      long n = std::strtol(val.c_str(), &end, 10);
      if (val.empty() || *end != '\0' || n < 1 || n > 1000000) {
        fail("--iters must be an integer in 1..1000000, not '" + val + "'");
      }
      o.iters = static_cast<unsigned int>(n);
      o.iters_set = true;
    } else if (a == "--ts") {
      try {
        o.ts = parse_number(val, "--ts");
      } catch (const std::exception &e) {
        fail(e.what());
      }
      if (!(o.ts > 0.0)) {
        fail("--ts must be > 0, not '" + val + "'");
      }
      o.ts_set = true;
    } else {
      fail("unknown option '" + a + "' for " + argv[1] + " (see --help)");
    }
  }
  if (want_interaction && !interaction_set) {
    fail("ibvs4pts needs --interaction current|desired|mean");
  }
  return o;
}

void print_header()
{
  std::printf("k,vx,vy,vz,wx,wy,wz,e2,tx,ty,tz,tux,tuy,tuz,sat\n");
}

void print_pose_row(unsigned int k, const vpColVector &v, double e2, const vpHomogeneousMatrix &cMo,
                    double sat)
{
  vpTranslationVector t = cMo.getTranslationVector();
  vpThetaUVector tu(cMo.getRotationMatrix());
  std::printf("%u", k);
  for (unsigned int i = 0; i < 6; i++)
    std::printf(",%.17g", v[i]);
  std::printf(",%.17g", e2);
  for (unsigned int i = 0; i < 3; i++)
    std::printf(",%.17g", t[i]);
  for (unsigned int i = 0; i < 3; i++)
    std::printf(",%.17g", tu[i]);
  std::printf(",%.17g\n", sat);
}

// tutorial/visual-servo/ibvs/tutorial-ibvs-4pts.cpp, with the loop recorded.
int run_ibvs4pts(const Options &o)
{
  unsigned int iters = o.iters_set ? o.iters : 150;
  double ts = o.ts_set ? o.ts : 0.040;
  vpServo::vpServoIteractionMatrixType type = vpServo::CURRENT;
  if (o.interaction == "desired")
    type = vpServo::DESIRED;
  else if (o.interaction == "mean")
    type = vpServo::MEAN;

  vpHomogeneousMatrix cdMo(0, 0, 0.75, 0, 0, 0);
  vpHomogeneousMatrix cMo(0.15, -0.1, 1., vpMath::rad(10), vpMath::rad(-10), vpMath::rad(50));

  vpPoint point[4];
  point[0].setWorldCoordinates(-0.1, -0.1, 0);
  point[1].setWorldCoordinates(0.1, -0.1, 0);
  point[2].setWorldCoordinates(0.1, 0.1, 0);
  point[3].setWorldCoordinates(-0.1, 0.1, 0);

  vpServo task;
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(type);
  task.setLambda(0.5);

  vpFeaturePoint p[4], pd[4];
  for (unsigned int i = 0; i < 4; i++) {
    point[i].track(cdMo);
    vpFeatureBuilder::create(pd[i], point[i]);
    point[i].track(cMo);
    vpFeatureBuilder::create(p[i], point[i]);
    task.addFeature(p[i], pd[i]);
  }

  vpHomogeneousMatrix wMc, wMo;
  vpSimulatorCamera robot;
  robot.setSamplingTime(ts);
  robot.getPosition(wMc);
  wMo = wMc * cMo;

  std::printf("# task: ViSP %s tutorial-ibvs-4pts (tutorial/visual-servo/ibvs/tutorial-ibvs-4pts.cpp)\n",
              VISP_VERSION_STR);
  std::printf("# cdMo: 0,0,0.75,0,0,0 (t m, thetau rad); cMo0: 0.15,-0.1,1,%.17g,%.17g,%.17g\n",
              vpMath::rad(10), vpMath::rad(-10), vpMath::rad(50));
  std::printf("# points (object frame): -0.1,-0.1,0; 0.1,-0.1,0; 0.1,0.1,0; -0.1,0.1,0\n");
  std::printf("# servo: EYEINHAND_CAMERA; interaction: %s; inversion: PSEUDO_INVERSE (threshold "
              "%.17g); lambda: 0.5\n",
              o.interaction.c_str(), task.getPseudoInverseThreshold());
  std::printf("# robot: vpSimulatorCamera; Ts: %.17g s; iterations: %u; wMc0 = identity\n",
              robot.getSamplingTime(), iters);
  std::printf("# row k: cMo (t, thetau) at which v_k is computed; v_k in the camera frame; "
              "e2 = |s - s*|^2 (x, y normalised)\n");
  print_header();

  unsigned int saturated = 0;
  for (unsigned int iter = 0; iter < iters; iter++) {
    robot.getPosition(wMc);
    cMo = wMc.inverse() * wMo;
    for (unsigned int i = 0; i < 4; i++) {
      point[i].track(cMo);
      vpFeatureBuilder::create(p[i], point[i]);
    }
    vpColVector v = task.computeControlLaw();
    double sat = saturation_scale(v, robot);
    if (sat != 1.0)
      saturated++;
    print_pose_row(iter, v, task.getError().sumSquare(), cMo, sat);
    robot.setVelocity(vpRobot::CAMERA_FRAME, v);
  }
  std::printf("# saturated iterations: %u\n", saturated);
  return 0;
}

// example/robot-simulator/camera/servoSimu3D_cdMc_CamVelocity.cpp, with the loop recorded.
int run_pbvs(const Options &o)
{
  unsigned int iters = o.iters_set ? o.iters : 200;

  vpServo task;
  vpSimulatorCamera robot;
  if (o.ts_set)
    robot.setSamplingTime(o.ts);

  vpPoseVector c_r_o(0.1, 0.2, 2, vpMath::rad(20), vpMath::rad(10), vpMath::rad(50));
  vpHomogeneousMatrix cMo(c_r_o);

  vpHomogeneousMatrix wMc, wMo;
  robot.getPosition(wMc);
  wMo = wMc * cMo;

  vpPoseVector cd_r_o(0, 0, 1, vpMath::rad(0), vpMath::rad(0), vpMath::rad(0));
  vpHomogeneousMatrix cdMo(cd_r_o);

  vpHomogeneousMatrix cdMc;
  cdMc = cdMo * cMo.inverse();

  vpFeatureTranslation t(vpFeatureTranslation::cdMc);
  vpFeatureThetaU tu(vpFeatureThetaU::cdRc);
  t.buildFrom(cdMc);
  tu.buildFrom(cdMc);

  vpFeatureTranslation td(vpFeatureTranslation::cdMc);
  vpFeatureThetaU tud(vpFeatureThetaU::cdRc);

  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(vpServo::CURRENT);
  task.addFeature(t, td);
  task.addFeature(tu, tud);
  task.setLambda(1);

  std::printf("# task: ViSP %s servoSimu3D_cdMc_CamVelocity "
              "(example/robot-simulator/camera/servoSimu3D_cdMc_CamVelocity.cpp)\n",
              VISP_VERSION_STR);
  std::printf("# cdMo: 0,0,1,0,0,0; cMo0: 0.1,0.2,2,%.17g,%.17g,%.17g (vpPoseVector t, thetau rad)\n",
              vpMath::rad(20), vpMath::rad(10), vpMath::rad(50));
  std::printf("# features: s = (vpFeatureTranslation(cdMc) of cdMc, vpFeatureThetaU(cdRc) of cdMc), "
              "s* = 0; cdMc = cdMo * cMo.inverse() each iteration\n");
  std::printf("# servo: EYEINHAND_CAMERA; interaction: current; inversion: PSEUDO_INVERSE (threshold "
              "%.17g); lambda: 1\n",
              task.getPseudoInverseThreshold());
  std::printf("# robot: vpSimulatorCamera; Ts: %.17g s (%s); iterations: %u (the example's loop runs "
              "200); wMc0 = identity\n",
              robot.getSamplingTime(),
              o.ts_set ? "set by --ts" : "vpRobotSimulator's default 0.040f, never set by the example",
              iters);
  std::printf("# row k: cMo (t, thetau) at which v_k is computed; v_k in the camera frame; "
              "e2 = |s - s*|^2\n");
  print_header();

  unsigned int saturated = 0;
  for (unsigned int iter = 0; iter < iters; iter++) {
    robot.getPosition(wMc);
    cMo = wMc.inverse() * wMo;
    cdMc = cdMo * cMo.inverse();
    t.buildFrom(cdMc);
    tu.buildFrom(cdMc);
    vpColVector v = task.computeControlLaw();
    double sat = saturation_scale(v, robot);
    if (sat != 1.0)
      saturated++;
    print_pose_row(iter, v, task.getError().sumSquare(), cMo, sat);
    robot.setVelocity(vpRobot::CAMERA_FRAME, v);
  }
  std::printf("# saturated iterations: %u\n", saturated);
  return 0;
}

vpHomogeneousMatrix pose_at(const std::vector<std::string> &tok, size_t at, const std::string &what)
{
  double x[6];
  for (size_t i = 0; i < 6; i++) {
    x[i] = parse_number(tok.at(at + i), what + " number " + std::to_string(i + 1));
  }
  return vpHomogeneousMatrix(x[0], x[1], x[2], x[3], x[4], x[5]);
}

double sign_of(const std::string &tok)
{
  double s = parse_number(tok, "SIGN");
  if (s != 1.0 && s != -1.0) {
    throw std::runtime_error("SIGN must be 1 or -1, not '" + tok + "'");
  }
  return s;
}

void need(const std::vector<std::string> &tok, size_t n, const std::string &form)
{
  if (tok.size() != n) {
    throw std::runtime_error(tok[0] + " takes " + std::to_string(n - 1) + " fields (" + form + "), got " +
                             std::to_string(tok.size() - 1));
  }
}

std::vector<double> flatten(const vpMatrix &M)
{
  std::vector<double> out;
  for (unsigned int i = 0; i < M.getRows(); i++)
    for (unsigned int j = 0; j < M.getCols(); j++)
      out.push_back(M[i][j]);
  return out;
}

std::vector<double> interaction_case(const std::vector<std::string> &tok)
{
  const std::string &kind = tok[0];
  if (kind == "point") {
    need(tok, 15, "SIGN px py u0 v0 tx ty tz tux tuy tuz X Y Z");
    double sign = sign_of(tok[1]);
    double px = parse_number(tok[2], "px");
    double py = parse_number(tok[3], "py");
    parse_number(tok[4], "u0");
    parse_number(tok[5], "v0");
    vpHomogeneousMatrix cMf = pose_at(tok, 6, "cMf");
    double X = parse_number(tok[12], "X");
    double Y = parse_number(tok[13], "Y");
    double Z = parse_number(tok[14], "Z");
    if (!(Z > 0.0)) {
      throw std::runtime_error("Z must be > 0 (the point is given in the camera frame), not '" + tok[14] + "'");
    }
    vpFeaturePoint s;
    s.set_xyZ(X / Z, Y / Z, Z);
    vpMatrix K(2, 2);
    K[0][0] = sign * px;
    K[1][1] = sign * py;
    vpMatrix J = K * s.interaction() * vpVelocityTwistMatrix(cMf);
    return flatten(J);
  }
  if (kind == "thetau") {
    need(tok, 15, "SIGN cdRc|cRcd tx ty tz tux tuy tuz ax ay az aux auy auz");
    double sign = sign_of(tok[1]);
    vpFeatureThetaU::vpFeatureThetaURotationRepresentationType rep;
    if (tok[2] == "cdRc")
      rep = vpFeatureThetaU::cdRc;
    else if (tok[2] == "cRcd")
      rep = vpFeatureThetaU::cRcd;
    else
      throw std::runtime_error("thetau REP must be cdRc or cRcd, not '" + tok[2] + "'");
    vpHomogeneousMatrix M = pose_at(tok, 3, "rotation pose");
    vpHomogeneousMatrix cMf = pose_at(tok, 9, "cMf");
    vpFeatureThetaU s(rep);
    s.buildFrom(M);
    vpMatrix J = sign * (s.interaction() * vpVelocityTwistMatrix(cMf));
    return flatten(J);
  }
  if (kind == "translation") {
    need(tok, 15, "SIGN cdMc|cMcd|cMo tx ty tz tux tuy tuz ax ay az aux auy auz");
    double sign = sign_of(tok[1]);
    vpFeatureTranslation::vpFeatureTranslationRepresentationType rep;
    if (tok[2] == "cdMc")
      rep = vpFeatureTranslation::cdMc;
    else if (tok[2] == "cMcd")
      rep = vpFeatureTranslation::cMcd;
    else if (tok[2] == "cMo")
      rep = vpFeatureTranslation::cMo;
    else
      throw std::runtime_error("translation REP must be cdMc, cMcd or cMo, not '" + tok[2] + "'");
    vpHomogeneousMatrix M = pose_at(tok, 3, "feature pose");
    vpHomogeneousMatrix cMf = pose_at(tok, 9, "cMf");
    vpFeatureTranslation s(rep);
    s.buildFrom(M);
    vpMatrix J = sign * (s.interaction() * vpVelocityTwistMatrix(cMf));
    return flatten(J);
  }
  if (kind == "expmap") {
    need(tok, 8, "vx vy vz wx wy wz dt");
    vpColVector v(6);
    for (unsigned int i = 0; i < 6; i++)
      v[i] = parse_number(tok[1 + i], "twist number " + std::to_string(i + 1));
    double dt = parse_number(tok[7], "dt");
    vpHomogeneousMatrix M = vpExponentialMap::direct(v, dt);
    std::vector<double> out;
    for (unsigned int i = 0; i < 3; i++)
      for (unsigned int j = 0; j < 3; j++)
        out.push_back(M[i][j]);
    for (unsigned int i = 0; i < 3; i++)
      out.push_back(M[i][3]);
    return out;
  }
  throw std::runtime_error("unknown case '" + kind + "' (point, thetau, translation or expmap)");
}

int run_interaction()
{
  std::string line;
  unsigned long lineno = 0;
  while (std::getline(std::cin, line)) {
    lineno++;
    std::istringstream in(line);
    std::vector<std::string> tok;
    std::string w;
    while (in >> w)
      tok.push_back(w);
    if (tok.empty() || tok[0][0] == '#') {
      std::printf("%s\n", line.c_str());
      continue;
    }
    try {
      print_numbers(interaction_case(tok));
    } catch (const std::exception &e) {
      fail("interaction: stdin line " + std::to_string(lineno) + ": " + e.what());
    }
  }
  return 0;
}

} // namespace

int main(int argc, char **argv)
{
  // ViSP writes diagnostics to std::cout; keep stdout for the CSV alone.
  std::cout.rdbuf(std::cerr.rdbuf());
  std::string help = HELP;
  const std::string ph = "VISP_VERSION_STR_PLACEHOLDER";
  help.replace(help.find(ph), ph.size(), VISP_VERSION_STR);
  if (argc < 2) {
    std::fprintf(stderr, "%s", help.c_str());
    fail("missing subcommand");
  }
  std::string cmd = argv[1];
  try {
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::printf("%s", help.c_str());
      return 0;
    }
    if (cmd == "ibvs4pts")
      return run_ibvs4pts(parse_options(argc, argv, true));
    if (cmd == "pbvs")
      return run_pbvs(parse_options(argc, argv, false));
    if (cmd == "interaction") {
      if (argc != 2)
        fail("interaction takes no options; it reads cases from stdin (see --help)");
      return run_interaction();
    }
  } catch (const vpException &e) {
    fail(std::string("ViSP exception: ") + e.what());
  }
  fail("unknown subcommand '" + cmd + "' (see --help)");
}
