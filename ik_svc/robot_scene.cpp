// RobotScene: scene YAML (strict, services/config), URDFs (urdfdom), chains and limits.
#include "ik_svc/robot_scene.hpp"

#include <urdf_parser/urdf_parser.h>

#include <array>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "services/config/config.hpp"
#include "services/core/share_dir.hpp"

namespace egomi::ik {
namespace {

Eigen::Isometry3d read_pose(const config::Section& parent, const std::string& key) {
  const config::Section s = parent.child(key);
  const auto xyz = s.require<std::array<double, 3>>("xyz", config::Range{-5.0, 5.0});
  const auto rpy = s.require<std::array<double, 3>>("rpy", config::Range{-7.0, 7.0});
  return pose_from_xyz_rpy(Eigen::Vector3d(xyz[0], xyz[1], xyz[2]),
                           Eigen::Vector3d(rpy[0], rpy[1], rpy[2]));
}

std::vector<std::string> names_of(const KinematicChain& chain, int first, int count) {
  std::vector<std::string> names;
  for (int i = first; i < first + count; ++i) names.push_back(chain.joints()[static_cast<std::size_t>(i)].name);
  return names;
}

void fill_limits(const KinematicChain& chain, int first, int count, int out_offset,
                 Eigen::VectorXd& lower, Eigen::VectorXd& upper, Eigen::VectorXd& velocity) {
  for (int i = 0; i < count; ++i) {
    const ChainJoint& j = chain.joints()[static_cast<std::size_t>(first + i)];
    lower[out_offset + i] = j.lower;
    upper[out_offset + i] = j.upper;
    velocity[out_offset + i] = j.velocity;
  }
}

template <std::size_t N>
Eigen::VectorXd read_nominal(const config::Section& parent) {
  const auto q = parent.require<std::array<double, N>>("q_nominal_rad", config::Range{-7.0, 7.0});
  return Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(N));
}

void check_nominal(const config::Section& parent, const Eigen::VectorXd& q, const Eigen::VectorXd& lower,
                   const Eigen::VectorXd& upper, const std::vector<std::string>& names) {
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (q[i] < lower[i] || q[i] > upper[i]) {
      parent.fail("q_nominal_rad", names[static_cast<std::size_t>(i)] + " at " + std::to_string(q[i]) +
                                       " rad is outside its limits [" + std::to_string(lower[i]) + ", " +
                                       std::to_string(upper[i]) + "]");
    }
  }
}

}  // namespace

std::shared_ptr<urdf::ModelInterface> load_urdf(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open URDF " + path.string());
  std::stringstream text;
  text << in.rdbuf();
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text.str());
  if (!model) throw std::invalid_argument("urdfdom could not parse " + path.string());
  return model;
}

Eigen::Isometry3d pose_from_xyz_rpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  urdf::Pose pose;
  pose.position = urdf::Vector3(xyz.x(), xyz.y(), xyz.z());
  pose.rotation.setFromRPY(rpy.x(), rpy.y(), rpy.z());
  return pose_from_urdf(pose);
}

std::filesystem::path RobotScene::default_scene_path() { return share_dir() / "robot" / "egomi_scene.yaml"; }

RobotScene RobotScene::load(const std::filesystem::path& scene_yaml) {
  const config::ConfigFile file = config::ConfigFile::load(scene_yaml);
  file.check_sections({"body", "neck"});
  const std::filesystem::path dir = scene_yaml.parent_path();
  RobotScene scene;

  const config::Section body = file.section("body");
  scene.body_model_ = load_urdf(dir / body.require<std::string>("urdf"));
  const std::string root = body.require<std::string>("root_link");
  const std::string torso_tip = body.require<std::string>("torso_tip_link");
  const std::string left_flange = body.require<std::string>("left_flange_link");
  const std::string right_flange = body.require<std::string>("right_flange_link");
  const Eigen::Isometry3d X_FT_left = read_pose(body, "X_FT_left");
  const Eigen::Isometry3d X_FT_right = read_pose(body, "X_FT_right");
  scene.body_nominal_ = read_nominal<kBodyDof>(body);

  const config::Section neck = file.section("neck");
  scene.neck_model_ = load_urdf(dir / neck.require<std::string>("urdf"));
  const std::string neck_root = neck.require<std::string>("root_link");
  const std::string neck_flange = neck.require<std::string>("flange_link");
  const std::string mount_link = neck.require<std::string>("mount_link");
  scene.X_TN_ = read_pose(neck, "X_TN");
  const Eigen::Isometry3d X_FC = read_pose(neck, "X_FC");
  scene.neck_nominal_ = read_nominal<kNeckDof>(neck);
  file.finish();

  const KinematicChain torso(*scene.body_model_, root, torso_tip);
  scene.left_ = std::make_shared<KinematicChain>(*scene.body_model_, root, left_flange, X_FT_left);
  scene.right_ = std::make_shared<KinematicChain>(*scene.body_model_, root, right_flange, X_FT_right);
  scene.mount_ = std::make_shared<KinematicChain>(*scene.body_model_, root, mount_link);
  scene.neck_ = std::make_shared<KinematicChain>(*scene.neck_model_, neck_root, neck_flange, X_FC);
  const auto expect_dof = [&](const KinematicChain& c, int dof, const std::string& what) {
    if (c.dof() != dof) {
      body.fail(what, "chain " + c.root_link() + " -> " + c.tip_link() + " has " +
                          std::to_string(c.dof()) + " actuated joints, expected " + std::to_string(dof));
    }
  };
  expect_dof(torso, kTorsoDof, "torso_tip_link");
  expect_dof(*scene.left_, kTorsoDof + kArmDof, "left_flange_link");
  expect_dof(*scene.right_, kTorsoDof + kArmDof, "right_flange_link");
  if (scene.neck_->dof() != kNeckDof) neck.fail("flange_link", "the neck chain must have 6 actuated joints");
  scene.torso_names_ = names_of(torso, 0, kTorsoDof);
  if (names_of(*scene.left_, 0, kTorsoDof) != scene.torso_names_ ||
      names_of(*scene.right_, 0, kTorsoDof) != scene.torso_names_) {
    body.fail("torso_tip_link", "both arm chains must start with the torso joints");
  }
  const std::vector<std::string> mount_names = names_of(*scene.mount_, 0, scene.mount_->dof());
  if (scene.mount_->dof() > kTorsoDof ||
      !std::equal(mount_names.begin(), mount_names.end(), scene.torso_names_.begin())) {
    neck.fail("mount_link", "the neck must be mounted on a torso link (" + mount_link + " is not)");
  }
  scene.left_names_ = names_of(*scene.left_, kTorsoDof, kArmDof);
  scene.right_names_ = names_of(*scene.right_, kTorsoDof, kArmDof);
  scene.neck_names_ = names_of(*scene.neck_, 0, kNeckDof);

  scene.body_lower_.resize(kBodyDof);
  scene.body_upper_.resize(kBodyDof);
  scene.body_velocity_.resize(kBodyDof);
  fill_limits(*scene.left_, 0, kTorsoDof, 0, scene.body_lower_, scene.body_upper_, scene.body_velocity_);
  fill_limits(*scene.left_, kTorsoDof, kArmDof, kLeftArmOffset, scene.body_lower_, scene.body_upper_,
              scene.body_velocity_);
  fill_limits(*scene.right_, kTorsoDof, kArmDof, kRightArmOffset, scene.body_lower_, scene.body_upper_,
              scene.body_velocity_);
  scene.neck_lower_.resize(kNeckDof);
  scene.neck_upper_.resize(kNeckDof);
  scene.neck_velocity_.resize(kNeckDof);
  fill_limits(*scene.neck_, 0, kNeckDof, 0, scene.neck_lower_, scene.neck_upper_, scene.neck_velocity_);
  std::vector<std::string> body_names = scene.torso_names_;
  body_names.insert(body_names.end(), scene.left_names_.begin(), scene.left_names_.end());
  body_names.insert(body_names.end(), scene.right_names_.begin(), scene.right_names_.end());
  check_nominal(body, scene.body_nominal_, scene.body_lower_, scene.body_upper_, body_names);
  check_nominal(neck, scene.neck_nominal_, scene.neck_lower_, scene.neck_upper_, scene.neck_names_);
  return scene;
}

const std::vector<std::string>& RobotScene::joint_names(const std::string& group) const {
  if (group == "torso") return torso_names_;
  if (group == "arm_left") return left_names_;
  if (group == "arm_right") return right_names_;
  if (group == "neck") return neck_names_;
  throw std::invalid_argument("no joint group '" + group + "'");
}

Eigen::VectorXd RobotScene::side_q(const Eigen::VectorXd& q_body, bool left) {
  Eigen::VectorXd q(kTorsoDof + kArmDof);
  q.head<kTorsoDof>() = q_body.head<kTorsoDof>();
  q.tail<kArmDof>() = q_body.segment<kArmDof>(left ? kLeftArmOffset : kRightArmOffset);
  return q;
}

Eigen::Isometry3d RobotScene::X_WL(const Eigen::VectorXd& q_body) const {
  return left_->forward_kinematics(side_q(q_body, true));
}

Eigen::Isometry3d RobotScene::X_WR(const Eigen::VectorXd& q_body) const {
  return right_->forward_kinematics(side_q(q_body, false));
}

Eigen::Isometry3d RobotScene::X_WN(const Eigen::VectorXd& q_torso) const {
  return mount_->forward_kinematics(q_torso.head(mount_->dof())) * X_TN_;
}

Eigen::Isometry3d RobotScene::X_WC(const Eigen::VectorXd& q_torso, const Eigen::VectorXd& q_neck) const {
  return X_WN(q_torso) * neck_->forward_kinematics(q_neck);
}

}  // namespace egomi::ik
