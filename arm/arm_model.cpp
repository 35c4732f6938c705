#include "arm/arm_model.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

namespace zerog {

namespace {

[[noreturn]] void Fail(const std::string& where, const std::string& why) {
  throw std::runtime_error(where + ": " + why);
}

KDL::Frame ToKdl(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  return KDL::Frame(KDL::Rotation::Quaternion(x, y, z, w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

// The line of every <link> and <joint> element by name, for messages (urdfdom keeps none).
struct ElementLines {
  std::map<std::string, int> link, joint;
};

ElementLines LinesOf(const std::string& xml) {
  ElementLines lines;
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) return lines;
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (!name) continue;
    if (e->ValueStr() == "link") lines.link.emplace(name, e->Row());
    if (e->ValueStr() == "joint") lines.joint.emplace(name, e->Row());
  }
  return lines;
}

// Problems found while reading the links and joints: all of them are reported together.
class Problems {
 public:
  Problems(const std::string& where, const std::string& xml)
      : where_(where), lines_(LinesOf(xml)) {}
  void Link(const std::string& name, const std::string& why) {
    Add(lines_.link, name, "link '" + name + "' " + why);
  }
  void Joint(const std::string& name, const std::string& why) {
    Add(lines_.joint, name, "joint '" + name + "' " + why);
  }
  void ThrowIfAny() const {
    if (items_.empty()) return;
    if (items_.size() == 1) throw std::runtime_error(items_.front());
    std::string text = std::to_string(items_.size()) + " problems:";
    for (const std::string& i : items_) text += "\n  " + i;
    throw std::runtime_error(text);
  }

 private:
  void Add(const std::map<std::string, int>& lines, const std::string& name,
           const std::string& what) {
    std::string item = where_;
    if (const auto it = lines.find(name); it != lines.end()) {
      item += ':';
      item += std::to_string(it->second);
    }
    item += ": ";
    item += what;
    items_.push_back(std::move(item));
  }
  std::string where_;
  ElementLines lines_;
  std::vector<std::string> items_;
};

std::string Joined(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}

// The shapes of a link's <collision> elements (visual false) or <visual> elements (visual true:
// meshes are read for drawing only, without a hull).
template <class Element>
std::vector<LinkShape> Shapes(const urdf::Link& link,
                              const std::vector<std::shared_ptr<Element>>& elements, bool visual,
                              const ResourcePaths& paths, Problems& problems) {
  std::vector<LinkShape> out;
  int element = 0;
  for (const auto& c : elements) {
    ++element;
    if (!c || !c->geometry) continue;
    std::string which = visual ? "visual " : "collision ";
    which += std::to_string(element);
    which += ": ";
    LinkShape s;
    s.p_L = Vec3(c->origin.position.x, c->origin.position.y, c->origin.position.z);
    double x, y, z, w;
    c->origin.rotation.getQuaternion(x, y, z, w);
    s.q_L = Quat(w, x, y, z).normalized();
    switch (c->geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*c->geometry);
        s.kind = LinkShape::Kind::kBox;
        s.size = 0.5 * Vec3(b.dim.x, b.dim.y, b.dim.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cy = static_cast<const urdf::Cylinder&>(*c->geometry);
        s.kind = LinkShape::Kind::kCylinder;
        s.size = Vec3(cy.radius, cy.length, 0.0);
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& sp = static_cast<const urdf::Sphere&>(*c->geometry);
        s.kind = LinkShape::Kind::kSphere;
        s.size = Vec3(sp.radius, 0.0, 0.0);
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& m = static_cast<const urdf::Mesh&>(*c->geometry);
        s.kind = LinkShape::Kind::kMesh;
        s.size = Vec3(m.scale.x, m.scale.y, m.scale.z);
        std::vector<std::string> tried;
        const auto file = ResolveResource(m.filename, paths, &tried);
        if (!file) {
          problems.Link(link.name,
                        which + "mesh '" + m.filename + "' not found; looked in " + Joined(tried));
          continue;
        }
        try {
          s.mesh = LoadMeshGeometry(*file, s.size, !visual);
        } catch (const std::runtime_error& e) {
          problems.Link(link.name, which + e.what());
          continue;
        }
        out.push_back(s);
        continue;
      }
      default:
        problems.Link(link.name, which + "geometry must be a box, cylinder, sphere or mesh");
        continue;
    }
    if ((s.size.array() < 0.0).any() || !s.size.allFinite()) {
      problems.Link(link.name, which + "geometry with a negative size");
      continue;
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace

ArmModel LoadArmUrdf(const std::string& xml, const std::string& where, const std::string& base,
                     const std::string& tool, const ResourcePaths& paths) {
  // urdfdom logs parse errors to stderr; they come back as our message instead. Set once: the
  // level is a global, and batches load arms from several threads.
  static std::once_flag quiet;
  std::call_once(quiet,
                 [] { console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE); });
  // An expanded URDF may keep the xmlns:xacro declaration; xacro elements mean it was not expanded.
  if (xml.find("<xacro:") != std::string::npos) {
    Fail(where, "uses xacro macros: expand it first (xacro FILE > arm.urdf) and name the .urdf");
  }
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) Fail(where, "not a valid URDF document");
  Problems problems(where, xml);
  ArmModel arm;
  arm.name = model->getName();

  urdf::LinkConstSharedPtr root = base.empty() ? model->getRoot() : model->getLink(base);
  if (!root) Fail(where, "no link named '" + base + "'");
  urdf::LinkConstSharedPtr tip;
  if (tool.empty()) {
    tip = root;
    while (!tip->child_links.empty()) {
      if (tip->child_links.size() > 1) {
        Fail(where, "link '" + tip->name + "' branches: name the tool link (arm.tool_link)");
      }
      tip = tip->child_links.front();
    }
  } else {
    tip = model->getLink(tool);
    if (!tip) Fail(where, "no link named '" + tool + "'");
  }

  // Walk up from the tip to the base, then build the chain downwards.
  std::vector<urdf::LinkConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr l = tip; l != root; l = l->getParent()) {
    if (!l->getParent()) Fail(where, "link '" + tip->name + "' is not below '" + root->name + "'");
    path.push_back(l);
  }
  if (path.empty()) Fail(where, "the tool link is the base link");
  arm.base_shapes = Shapes(*root, root->collision_array, false, paths, problems);
  arm.base_visuals = Shapes(*root, root->visual_array, true, paths, problems);

  std::vector<double> lo, hi, vel;
  KDL::Frame X_B = KDL::Frame::Identity();  // of the current segment at q = 0
  bool first_joint = true;
  double reach = 0.0;
  for (auto it = path.rbegin(); it != path.rend(); ++it) {
    const urdf::Link& link = **it;
    const urdf::Joint& j = *link.parent_joint;
    const KDL::Frame F = ToKdl(j.parent_to_joint_origin_transform);
    const KDL::Vector axis(j.axis.x, j.axis.y, j.axis.z);
    KDL::Joint joint;
    switch (j.type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: {
        if (axis.Norm() < 1e-9) problems.Joint(j.name, "has a zero axis");
        joint = KDL::Joint(j.name, F.p, F.M * axis, KDL::Joint::RotAxis);
        const bool limited = j.type == urdf::Joint::REVOLUTE && j.limits;
        lo.push_back(limited ? j.limits->lower : -1e9);
        hi.push_back(limited ? j.limits->upper : 1e9);
        const double v = j.limits ? j.limits->velocity : 0.0;
        if (!(v > 0.0)) problems.Joint(j.name, "needs a positive <limit velocity=...>");
        if (!(lo.back() < hi.back())) {
          problems.Joint(j.name, "has an empty range (lower " + std::to_string(lo.back()) +
                                     " rad >= upper " + std::to_string(hi.back()) + " rad)");
        }
        vel.push_back(v);
        arm.joint_names.push_back(j.name);
        if (first_joint) {
          arm.shoulder_B = Vec3((X_B * F).p.x(), (X_B * F).p.y(), (X_B * F).p.z());
          first_joint = false;
        } else {
          reach += F.p.Norm();
        }
        break;
      }
      case urdf::Joint::FIXED:
        joint = KDL::Joint(j.name, KDL::Joint::Fixed);
        if (!first_joint) reach += F.p.Norm();
        break;
      default:
        problems.Joint(j.name, "is neither revolute, continuous nor fixed (the only joints moved)");
        joint = KDL::Joint(j.name, KDL::Joint::Fixed);
    }
    arm.chain.addSegment(KDL::Segment(link.name, joint, F));
    X_B = X_B * F;
    arm.link_names.push_back(link.name);
    arm.link_shapes.push_back(Shapes(link, link.collision_array, false, paths, problems));
    arm.link_visuals.push_back(Shapes(link, link.visual_array, true, paths, problems));
  }
  problems.ThrowIfAny();
  if (arm.joint_names.empty()) Fail(where, "the chain has no movable joint");
  const int n = arm.dof();
  arm.q_min_rad = Eigen::Map<Eigen::VectorXd>(lo.data(), n);
  arm.q_max_rad = Eigen::Map<Eigen::VectorXd>(hi.data(), n);
  arm.qd_max_rad_s = Eigen::Map<Eigen::VectorXd>(vel.data(), n);
  arm.reach_m = reach;
  return arm;
}

const std::string& ShippedArmUrdf() {
  static const std::string xml =
#include "arm/space_arm7_urdf.inc"
      ;
  return xml;
}

}  // namespace zerog
