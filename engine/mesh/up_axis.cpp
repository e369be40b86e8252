#include "engine/mesh/up_axis.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include <Eigen/Geometry>

namespace atlas {

Eigen::Vector3d parse_up_axis(const std::string& text) {
  std::string s = text;
  double sign = 1.0;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    sign = s[0] == '-' ? -1.0 : 1.0;
    s = s.substr(1);
  }
  if (s == "x" || s == "X") return Eigen::Vector3d(sign, 0, 0);
  if (s == "y" || s == "Y") return Eigen::Vector3d(0, sign, 0);
  if (s == "z" || s == "Z") return Eigen::Vector3d(0, 0, sign);
  throw std::invalid_argument("up axis '" + text + "' is not one of +x, -x, +y, -y, +z, -z");
}

Eigen::Matrix3d rotation_to_z_up(const Eigen::Vector3d& up) {
  const Eigen::Vector3d u = up.normalized();
  Eigen::Matrix3d R;
  // The six axis-aligned cases are written out so that they are exact (no 6e-17 residues).
  if (u.isApprox(Eigen::Vector3d::UnitZ())) return Eigen::Matrix3d::Identity();
  if (u.isApprox(-Eigen::Vector3d::UnitZ())) {  // half turn about x
    R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    return R;
  }
  if (u.isApprox(Eigen::Vector3d::UnitY())) {  // quarter turn about x: y -> z
    R << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    return R;
  }
  if (u.isApprox(-Eigen::Vector3d::UnitY())) {  // quarter turn about x: -y -> z
    R << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    return R;
  }
  if (u.isApprox(Eigen::Vector3d::UnitX())) {  // quarter turn about y: x -> z
    R << 0, 0, -1, 0, 1, 0, 1, 0, 0;
    return R;
  }
  if (u.isApprox(-Eigen::Vector3d::UnitX())) {  // quarter turn about y: -x -> z
    R << 0, 0, 1, 0, 1, 0, -1, 0, 0;
    return R;
  }
  return Eigen::Quaterniond::FromTwoVectors(u, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Matrix3d parse_orientation(const std::string& text) {
  const size_t at = text.find('@');
  const Eigen::Matrix3d up = rotation_to_z_up(parse_up_axis(text.substr(0, at)));
  if (at == std::string::npos) return up;
  const std::string lean = text.substr(at + 1);
  const size_t colon = lean.find(':');
  const std::string axis = lean.substr(0, colon);
  const std::string number = colon == std::string::npos ? "" : lean.substr(colon + 1);
  char* end = nullptr;
  const double degrees = number.empty() ? 0 : std::strtod(number.c_str(), &end);
  if ((axis != "x" && axis != "y") || number.empty() || *end != '\0' || !(std::fabs(degrees) <= 90))
    throw std::invalid_argument("orientation '" + text +
                                "': the lean after '@' must be x:DEGREES or y:DEGREES with "
                                "DEGREES a number within ±90, e.g. '+y@x:8'");
  const Eigen::Vector3d about = axis == "x" ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return Eigen::AngleAxisd(degrees * M_PI / 180.0, about).toRotationMatrix() * up;
}

void orient_z_up(Mesh& mesh, const std::string& up) {
  const Eigen::Matrix3d R = parse_orientation(up);
  if (R.isIdentity(0.0)) return;
  mesh.V = (mesh.V * R.transpose()).eval();
  mesh.centroid_origin = R * mesh.centroid_origin;
}

}  // namespace atlas
