// Gazebo SDF / URDF models (include/ftmr/import/sdf_model.hpp, docs/importers.md). tinyxml2 stays
// private to this file. Strategy: collect every link (its pose in the top model frame M, its
// inertial) and every motor plugin over the model and its merged includes, then express the
// rotors in the body frame B = base_link's frame moved to base_link's centre of mass.
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <tinyxml2.h>

#include "ftmr/core/format.hpp"
#include "ftmr/import/sdf_model.hpp"

namespace ftmr::import {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;
using Pose = Eigen::Isometry3d;

[[noreturn]] void fail(const std::string& file, int line, const std::string& key, const std::string& condition) {
  std::ostringstream s;
  s << file;
  if (line > 0) s << ':' << line;
  s << ": " << key << ": " << condition;
  throw ImportError(s.str());
}

std::string trim(const char* text) {
  std::string s = text ? text : "";
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

double parse_number(const std::string& text, const std::string& file, int line, const std::string& key) {
  if (text.empty()) fail(file, line, key, "expected a number, got nothing");
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) fail(file, line, key, "expected a number, got \"" + text + "\"");
  if (!std::isfinite(v) || errno == ERANGE) fail(file, line, key, "expected a finite number, got \"" + text + "\"");
  return v;
}

std::vector<double> parse_numbers(const std::string& text, const std::string& file, int line, const std::string& key) {
  std::istringstream in(text);
  std::vector<double> out;
  std::string w;
  while (in >> w) out.push_back(parse_number(w, file, line, key));
  return out;
}

/// R = Rz(yaw) Ry(pitch) Rx(roll) (SDF and URDF fixed-axis roll-pitch-yaw).
Pose make_pose(double x, double y, double z, double roll, double pitch, double yaw) {
  Pose p = Pose::Identity();
  p.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
                Eigen::AngleAxisd(roll, Vec3::UnitX()))
                   .toRotationMatrix();
  p.translation() = Vec3(x, y, z);
  return p;
}

/// An SDF <pose> element ("x y z roll pitch yaw"); nullptr or empty text = identity.
Pose sdf_pose(const XMLElement* e, const std::string& file, const std::string& key) {
  if (!e) return Pose::Identity();
  const int line = e->GetLineNum();
  if (const char* rel = e->Attribute("relative_to"); rel && *rel && std::string(rel) != "__model__")
    fail(file, line, key, std::string("relative_to=\"") + rel +
                              "\" is not supported (poses must be relative to the model frame)");
  if (const char* rf = e->Attribute("rotation_format"); rf && std::string(rf) != "euler_rpy")
    fail(file, line, key, std::string("rotation_format=\"") + rf + "\" is not supported (only euler_rpy)");
  const std::vector<double> v = parse_numbers(trim(e->GetText()), file, line, key);
  if (v.empty()) return Pose::Identity();
  if (v.size() != 6) fail(file, line, key, "expected 6 numbers \"x y z roll pitch yaw\", got " + std::to_string(v.size()));
  double k = 1.0;
  if (const char* deg = e->Attribute("degrees"); deg && (std::string(deg) == "true" || std::string(deg) == "1"))
    k = M_PI / 180.0;
  return make_pose(v[0], v[1], v[2], k * v[3], k * v[4], k * v[5]);
}

/// A URDF <origin xyz="" rpy=""/>; nullptr = identity.
Pose urdf_origin(const XMLElement* e, const std::string& file, const std::string& key) {
  if (!e) return Pose::Identity();
  const int line = e->GetLineNum();
  std::vector<double> xyz = {0, 0, 0}, rpy = {0, 0, 0};
  if (const char* a = e->Attribute("xyz")) xyz = parse_numbers(trim(a), file, line, key + ".xyz");
  if (const char* a = e->Attribute("rpy")) rpy = parse_numbers(trim(a), file, line, key + ".rpy");
  if (xyz.size() != 3) fail(file, line, key + ".xyz", "expected 3 numbers");
  if (rpy.size() != 3) fail(file, line, key + ".rpy", "expected 3 numbers");
  return make_pose(xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]);
}

struct Inertial {
  double mass = 0;
  Mat3 inertia = Mat3::Zero();  ///< in the inertial frame
  Pose pose = Pose::Identity(); ///< inertial frame in the link frame
};

struct Link {
  std::string name, file;
  int line = 0;
  Pose X_ML = Pose::Identity();  ///< link frame in the top model frame
  std::optional<Inertial> inertial;
};

struct Plugin {
  std::string file;
  int line = 0;
  const XMLElement* element = nullptr;
};

struct Joint {
  std::string name, type, parent, child, file;
  int line = 0;
};

struct Collected {
  std::string model_name;
  std::vector<Link> links;
  std::vector<Plugin> plugins;
  std::vector<Joint> joints;
  std::vector<std::string> warnings;  ///< skipped includes (SdfModel::warnings)
  std::vector<std::string> files;
  std::vector<std::unique_ptr<XMLDocument>> docs;  ///< keep plugin elements alive
  unsigned long long bytes = 0;                     ///< parsed so far (kMaxSdfBytes)
};

/// ImportError once the model has more links, joints and plugins than kMaxSdfElements (a
/// multirotor has tens; the pose resolution walks joint chains, so the work grows with the square).
void check_elements(const Collected& c, const std::string& file, int line) {
  const size_t n = c.links.size() + c.joints.size() + c.plugins.size();
  if (n > static_cast<size_t>(kMaxSdfElements))
    fail(file, line, "model", "more than " + std::to_string(kMaxSdfElements) +
                                  " links, joints and motor plugins (a work limit, docs/limits.md)");
}

bool is_motor_plugin(const XMLElement* e) {
  const std::string name = e->Attribute("name") ? e->Attribute("name") : "";
  const std::string file = e->Attribute("filename") ? e->Attribute("filename") : "";
  return name.find("MulticopterMotorModel") != std::string::npos ||
         file.find("multicopter-motor-model") != std::string::npos ||
         file.find("gazebo_motor_model") != std::string::npos;
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// How to render a PX4-SITL_gazebo-classic template (scripts/jinja_gen.py: filename, env_dir).
std::string jinja_hint(const std::string& file) {
  const fs::path p(file);
  const std::string name = p.filename().string();
  const std::string out = ends_with(name, ".jinja") ? name.substr(0, name.size() - 6) : name + ".sdf";
  const std::string in_repo = "models/" + p.parent_path().filename().string() + "/" + name;
  return "a Jinja template (PX4-SITL_gazebo-classic models/*/*.sdf.jinja): render it first, in a "
         "PX4-SITL_gazebo-classic checkout: python3 scripts/jinja_gen.py " + in_repo + " . --stdout > " + out +
         " (needs the Debian packages python3-jinja2 and python3-numpy), then import " + out;
}

XMLDocument& parse_xml(Collected& c, const std::string& text, const std::string& file) {
  if (ends_with(file, ".jinja") || text.find("{%") != std::string::npos || text.find("{{") != std::string::npos)
    fail(file, 0, "file", jinja_hint(file));
  // Work limits before parsing (docs/limits.md): every include is a file read and parsed again.
  if (c.docs.size() >= static_cast<size_t>(kMaxSdfFiles))
    fail(file, 0, "include", "more than " + std::to_string(kMaxSdfFiles) +
                                 " files read for one model (the include tree repeats files; a work limit, "
                                 "docs/limits.md)");
  c.bytes += text.size();
  if (c.bytes > kMaxSdfBytes)
    fail(file, 0, "include", "more than " + std::to_string(kMaxSdfBytes >> 20) +
                                 " MiB read for one model over its includes (a work limit, docs/limits.md)");
  c.docs.push_back(std::make_unique<XMLDocument>());
  XMLDocument& doc = *c.docs.back();
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
    fail(file, doc.ErrorLineNum(), "XML", std::string("malformed: ") + doc.ErrorName() +
                                              (doc.ErrorStr() ? std::string(" (") + doc.ErrorStr() + ")" : ""));
  return doc;
}

/// Mass and inertia children of an SDF <inertial>.
Inertial sdf_inertial(const XMLElement* e, const std::string& file, const std::string& key) {
  Inertial in;
  const XMLElement* m = e->FirstChildElement("mass");
  if (!m) fail(file, e->GetLineNum(), key + "/mass", "required element is missing");
  in.mass = parse_number(trim(m->GetText()), file, m->GetLineNum(), key + "/mass");
  const XMLElement* I = e->FirstChildElement("inertia");
  if (!I) fail(file, e->GetLineNum(), key + "/inertia", "required element is missing");
  const auto get = [&](const char* n) {
    const XMLElement* x = I->FirstChildElement(n);
    return x ? parse_number(trim(x->GetText()), file, x->GetLineNum(), key + "/inertia/" + n) : 0.0;
  };
  for (const char* n : {"ixx", "iyy", "izz"})
    if (!I->FirstChildElement(n)) fail(file, I->GetLineNum(), key + "/inertia/" + n, "required element is missing");
  // Every element is read (and may throw ImportError) before the comma initializer starts: an
  // exception thrown inside `<<` leaves it unfinished, which Eigen asserts on while unwinding
  // (found by fuzz_sdf, tests/fuzz/regressions/sdf/crash-1b42e3cf...).
  const double ixx = get("ixx"), iyy = get("iyy"), izz = get("izz");
  const double ixy = get("ixy"), ixz = get("ixz"), iyz = get("iyz");
  in.inertia << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  in.pose = sdf_pose(e->FirstChildElement("pose"), file, key + "/pose");
  return in;
}

struct Resolver {
  const SdfOptions& options;

  std::optional<fs::path> resolve(const std::string& uri, const fs::path& including_dir,
                                  std::vector<std::string>* searched) const {
    const auto candidate = [&](const fs::path& p) -> std::optional<fs::path> {
      searched->push_back(p.string());
      std::error_code ec;
      if (fs::is_directory(p, ec)) {
        // gz-sim: model.sdf; Gazebo classic: the <sdf> file of model.config, else NAME.sdf.
        if (fs::is_regular_file(p / "model.sdf", ec)) return p / "model.sdf";
        const std::string name = p.filename().empty() ? p.parent_path().filename().string() : p.filename().string();
        if (fs::is_regular_file(p / "model.config", ec)) {
          XMLDocument cfg;
          const std::string text = read_import_file((p / "model.config").string());
          if (cfg.Parse(text.data(), text.size()) == tinyxml2::XML_SUCCESS && cfg.RootElement())
            for (const XMLElement* e = cfg.RootElement()->FirstChildElement("sdf"); e; e = e->NextSiblingElement("sdf")) {
              const std::string f = trim(e->GetText());
              if (!f.empty() && fs::is_regular_file(p / f, ec)) return p / f;
            }
        }
        if (fs::is_regular_file(p / (name + ".sdf"), ec)) return p / (name + ".sdf");
        if (fs::is_regular_file(p / (name + ".sdf.jinja"), ec))
          searched->back() += " (holds only " + name + ".sdf.jinja, " + jinja_hint((p / (name + ".sdf.jinja")).string()) + ")";
        return std::nullopt;
      }
      if (fs::is_regular_file(p, ec)) return p;
      return std::nullopt;
    };
    if (uri.rfind("model://", 0) == 0) {
      const std::string rest = uri.substr(8);
      for (const std::string& dir : options.model_path)
        if (auto p = candidate(fs::path(dir) / rest)) return p;
      return std::nullopt;
    }
    if (uri.rfind("file://", 0) == 0) return candidate(fs::path(uri.substr(7)));
    if (uri.find("://") != std::string::npos) return std::nullopt;
    const fs::path p(uri);
    if (p.is_absolute()) return candidate(p);
    if (auto c = candidate(including_dir / p)) return c;
    for (const std::string& dir : options.model_path)
      if (auto c = candidate(fs::path(dir) / p)) return c;
    return std::nullopt;
  }
};

void collect_sdf_model(const XMLElement* model, const Pose& X_MP, const std::string& file, int depth,
                       std::vector<std::string>& stack, const Resolver& resolver, Collected& c);

/// Reads the SDF file `path` (resolved), finds its <model> and collects it at `X_M_include`
/// (the include's <pose>, or nullopt for the model's own <pose>).
void collect_sdf_root(const XMLElement* root, const std::string& file, const std::optional<Pose>& include_pose,
                      const Pose& X_MP, int depth, std::vector<std::string>& stack, const Resolver& resolver,
                      Collected& c, bool top) {
  if (!root || std::string(root->Name()) != "sdf")
    fail(file, root ? root->GetLineNum() : 0, root ? root->Name() : "document", "expected an <sdf> root element");
  const XMLElement* model = root->FirstChildElement("model");
  if (!model) fail(file, root->GetLineNum(), "sdf/model", "no <model> element");
  if (top) c.model_name = model->Attribute("name") ? model->Attribute("name") : "";
  Pose X = X_MP;
  if (!top) X = X_MP * (include_pose ? *include_pose : sdf_pose(model->FirstChildElement("pose"), file, "model/pose"));
  collect_sdf_model(model, X, file, depth, stack, resolver, c);
}

void collect_sdf_file(const fs::path& path, const std::optional<Pose>& include_pose, const Pose& X_MP, int depth,
                      std::vector<std::string>& stack, const Resolver& resolver, Collected& c) {
  const std::string file = path.string();
  const std::string text = read_import_file(file);
  c.files.push_back(file);
  XMLDocument& doc = parse_xml(c, text, file);
  collect_sdf_root(doc.RootElement(), file, include_pose, X_MP, depth, stack, resolver, c, false);
}

void collect_sdf_model(const XMLElement* model, const Pose& X_MP, const std::string& file, int depth,
                       std::vector<std::string>& stack, const Resolver& resolver, Collected& c) {
  for (const XMLElement* e = model->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    if (tag == "link") {
      Link l;
      l.name = e->Attribute("name") ? e->Attribute("name") : "";
      l.file = file;
      l.line = e->GetLineNum();
      if (l.name.empty()) fail(file, l.line, "link", "name attribute is missing");
      for (const Link& other : c.links)
        if (other.name == l.name)
          fail(file, l.line, "link " + l.name, "defined twice (first at " + other.file + ":" + std::to_string(other.line) + ")");
      l.X_ML = X_MP * sdf_pose(e->FirstChildElement("pose"), file, "link " + l.name + "/pose");
      if (const XMLElement* in = e->FirstChildElement("inertial")) l.inertial = sdf_inertial(in, file, "link " + l.name + "/inertial");
      c.links.push_back(l);
      check_elements(c, file, e->GetLineNum());
    } else if (tag == "plugin") {
      if (is_motor_plugin(e)) c.plugins.push_back(Plugin{file, e->GetLineNum(), e});
    } else if (tag == "joint") {
      Joint j;
      j.name = e->Attribute("name") ? e->Attribute("name") : "";
      j.type = e->Attribute("type") ? e->Attribute("type") : "";
      const XMLElement* pa = e->FirstChildElement("parent");
      const XMLElement* ch = e->FirstChildElement("child");
      j.parent = pa ? trim(pa->GetText()) : "";
      j.child = ch ? trim(ch->GetText()) : "";
      j.file = file;
      j.line = e->GetLineNum();
      c.joints.push_back(j);
      check_elements(c, file, e->GetLineNum());
    } else if (tag == "include") {
      const int line = e->GetLineNum();
      const char* merge = e->Attribute("merge");
      const bool merged = merge && (std::string(merge) == "true" || std::string(merge) == "1");
      const XMLElement* u = e->FirstChildElement("uri");
      const std::string uri = u ? trim(u->GetText()) : "";
      if (uri.empty()) fail(file, line, "include/uri", "required element is missing or empty");
      if (depth + 1 > resolver.options.max_include_depth)
        fail(file, line, "include " + uri,
             "include depth exceeds " + std::to_string(resolver.options.max_include_depth) + " levels");
      std::vector<std::string> searched;
      const auto path = resolver.resolve(uri, fs::path(file).parent_path(), &searched);
      if (!path) {
        // Only the rotor plugins and base_link matter: a sensor or accessory that cannot be found
        // is skipped (an error the model then has lists it).
        std::string where;
        for (const std::string& w : searched) where += (where.empty() ? "" : ", ") + w;
        c.warnings.push_back(file + ":" + std::to_string(u->GetLineNum()) + ": include/uri: skipped: cannot resolve \"" +
                             uri + "\" (searched: " + (where.empty() ? "nothing; give --model-path DIR" : where) + ")");
        continue;
      }
      std::error_code ec;
      const std::string canon = fs::weakly_canonical(*path, ec).string();
      if (std::find(stack.begin(), stack.end(), canon) != stack.end()) {
        std::string chain;
        for (const std::string& st : stack) chain += st + " -> ";
        fail(file, line, "include " + uri, "include cycle: " + chain + canon);
      }
      std::optional<Pose> pose;
      if (const XMLElement* p = e->FirstChildElement("pose")) pose = sdf_pose(p, file, "include/pose");
      stack.push_back(canon);
      if (merged) {
        collect_sdf_file(*path, pose, X_MP, depth + 1, stack, resolver, c);
      } else {
        // A nested model keeps its own frame and scoped names; one without motor plugins (a
        // sensor) does not change the rotors and is skipped.
        Collected nested;
        collect_sdf_file(*path, pose, X_MP, depth + 1, stack, resolver, nested);
        if (!nested.plugins.empty())
          fail(file, line, "include",
               "only <include merge=\"true\"> is supported for a model with motor plugins (" + uri +
                   " has " + std::to_string(nested.plugins.size()) + "; a nested model keeps its own frame)");
        c.warnings.push_back(file + ":" + std::to_string(line) + ": include " + uri +
                             ": skipped: a nested model without motor plugins (its links and mass are not part of the "
                             "imported vehicle)");
        c.warnings.insert(c.warnings.end(), nested.warnings.begin(), nested.warnings.end());
      }
      stack.pop_back();
    } else if (tag == "model") {
      // A nested model (Gazebo classic writes sensors such as gps0 inline): skipped if it has no
      // motor plugin, as a nested include is.
      Collected nested;
      collect_sdf_model(e, X_MP, file, depth + 1, stack, resolver, nested);
      const std::string name = e->Attribute("name") ? e->Attribute("name") : "";
      if (!nested.plugins.empty())
        fail(file, e->GetLineNum(), "model " + name,
             "a nested <model> with motor plugins is not supported (use <include merge=\"true\">)");
      c.warnings.push_back(file + ":" + std::to_string(e->GetLineNum()) + ": model " + name +
                           ": skipped: a nested model without motor plugins (its links and mass are not part of the "
                           "imported vehicle)");
      c.warnings.insert(c.warnings.end(), nested.warnings.begin(), nested.warnings.end());
    }
  }
}

/// URDF: links placed by joint origins from base_link; plugins inside <gazebo>.
void collect_urdf(const XMLElement* robot, const std::string& file, Collected& c) {
  c.model_name = robot->Attribute("name") ? robot->Attribute("name") : "";
  struct Joint {
    std::string parent;
    Pose origin;
  };
  std::map<std::string, Joint> parent_of;  // child link -> joint
  std::map<std::string, const XMLElement*> links;
  for (const XMLElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    const std::string name = e->Attribute("name") ? e->Attribute("name") : "";
    if (name.empty()) fail(file, e->GetLineNum(), "link", "name attribute is missing");
    if (links.count(name)) fail(file, e->GetLineNum(), "link " + name, "defined twice");
    links[name] = e;
    if (links.size() + parent_of.size() > static_cast<size_t>(kMaxSdfElements))
      fail(file, e->GetLineNum(), "robot", "more than " + std::to_string(kMaxSdfElements) +
                                               " links and joints (a work limit, docs/limits.md)");
  }
  for (const XMLElement* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint")) {
    const std::string jname = e->Attribute("name") ? e->Attribute("name") : "";
    const XMLElement* p = e->FirstChildElement("parent");
    const XMLElement* ch = e->FirstChildElement("child");
    const std::string parent = p && p->Attribute("link") ? p->Attribute("link") : "";
    const std::string child = ch && ch->Attribute("link") ? ch->Attribute("link") : "";
    if (parent.empty() || child.empty())
      fail(file, e->GetLineNum(), "joint " + jname, "needs <parent link=\"...\"/> and <child link=\"...\"/>");
    if (parent_of.count(child)) fail(file, e->GetLineNum(), "joint " + jname, "link " + child + " has two parent joints");
    parent_of[child] = Joint{parent, urdf_origin(e->FirstChildElement("origin"), file, "joint " + jname + "/origin")};
    if (links.size() + parent_of.size() > static_cast<size_t>(kMaxSdfElements))
      fail(file, e->GetLineNum(), "robot", "more than " + std::to_string(kMaxSdfElements) +
                                               " links and joints (a work limit, docs/limits.md)");
  }
  for (const auto& [name, e] : links) {
    Link l;
    l.name = name;
    l.file = file;
    l.line = e->GetLineNum();
    // Chain of joints up to the root (bounded by the link count: a loop is refused).
    std::string at = name;
    for (size_t steps = 0; parent_of.count(at); ++steps) {
      if (steps > links.size()) fail(file, l.line, "link " + name, "its joints form a loop");
      const Joint& j = parent_of[at];
      l.X_ML = j.origin * l.X_ML;
      at = j.parent;
    }
    if (const XMLElement* in = e->FirstChildElement("inertial")) {
      Inertial inert;
      const std::string key = "link " + name + "/inertial";
      const XMLElement* m = in->FirstChildElement("mass");
      if (!m || !m->Attribute("value")) fail(file, in->GetLineNum(), key + "/mass", "needs value=\"...\"");
      inert.mass = parse_number(trim(m->Attribute("value")), file, m->GetLineNum(), key + "/mass");
      const XMLElement* I = in->FirstChildElement("inertia");
      if (!I) fail(file, in->GetLineNum(), key + "/inertia", "required element is missing");
      const auto get = [&](const char* n, bool required) {
        const char* a = I->Attribute(n);
        if (!a) {
          if (required) fail(file, I->GetLineNum(), key + "/inertia", std::string("attribute ") + n + " is missing");
          return 0.0;
        }
        return parse_number(trim(a), file, I->GetLineNum(), key + "/inertia " + n);
      };
      // All read before the comma initializer (see sdf_inertial: a throw inside `<<` asserts).
      const double ixx = get("ixx", true), iyy = get("iyy", true), izz = get("izz", true);
      const double ixy = get("ixy", false), ixz = get("ixz", false), iyz = get("iyz", false);
      inert.inertia << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
      inert.pose = urdf_origin(in->FirstChildElement("origin"), file, key + "/origin");
      l.inertial = inert;
    }
    c.links.push_back(l);
    check_elements(c, file, 0);
  }
  for (const XMLElement* g = robot->FirstChildElement("gazebo"); g; g = g->NextSiblingElement("gazebo"))
    for (const XMLElement* e = g->FirstChildElement("plugin"); e; e = e->NextSiblingElement("plugin"))
      if (is_motor_plugin(e)) c.plugins.push_back(Plugin{file, e->GetLineNum(), e});
}

struct PluginValues {
  SdfRotor rotor;
  std::string file;
  int line = 0;         ///< <plugin>
  int link_line = 0;    ///< <linkName>
  int number_line = 0;  ///< <motorNumber>
  std::vector<std::string> defaulted;  ///< drag elements left out (SdfModel::defaulted)
};

PluginValues read_plugin(const Plugin& p) {
  PluginValues v;
  v.file = p.file;
  v.line = p.line;
  const auto child = [&](const char* n) -> const XMLElement* {
    const XMLElement* e = p.element->FirstChildElement(n);
    if (!e) fail(p.file, p.line, std::string("plugin MulticopterMotorModel/") + n, "required element is missing");
    return e;
  };
  const auto num = [&](const char* n) {
    const XMLElement* e = child(n);
    return parse_number(trim(e->GetText()), p.file, e->GetLineNum(), std::string("plugin/") + n);
  };
  v.rotor.link = trim(child("linkName")->GetText());
  v.link_line = child("linkName")->GetLineNum();
  v.number_line = child("motorNumber")->GetLineNum();
  if (v.rotor.link.empty()) fail(p.file, p.line, "plugin/linkName", "must not be empty");
  const XMLElement* mn = child("motorNumber");
  const double number = num("motorNumber");
  if (number != std::floor(number) || number < 0 || number >= kMaxRotors)
    fail(p.file, mn->GetLineNum(), "plugin/motorNumber",
         "expected an integer 0.." + std::to_string(kMaxRotors - 1) + ", got " + trim(mn->GetText()));
  v.rotor.motor_number = static_cast<int>(number);
  const XMLElement* td = child("turningDirection");
  const std::string dir = trim(td->GetText());
  if (dir == "cw") {
    v.rotor.spin = Spin::kCW;
  } else if (dir == "ccw") {
    v.rotor.spin = Spin::kCCW;
  } else {
    fail(p.file, td->GetLineNum(), "plugin/turningDirection", "expected cw or ccw, got \"" + dir + "\"");
  }
  v.rotor.motor_constant = num("motorConstant");
  if (!(v.rotor.motor_constant > 0))
    fail(p.file, child("motorConstant")->GetLineNum(), "plugin/motorConstant",
         "must be > 0 N/(rad/s)^2, got " + format_number(v.rotor.motor_constant));
  v.rotor.moment_ratio = num("momentConstant");
  if (!(v.rotor.moment_ratio >= 0))
    fail(p.file, child("momentConstant")->GetLineNum(), "plugin/momentConstant",
         "must be >= 0 m, got " + format_number(v.rotor.moment_ratio));
  v.rotor.max_rot_velocity = num("maxRotVelocity");
  if (!(v.rotor.max_rot_velocity > 0))
    fail(p.file, child("maxRotVelocity")->GetLineNum(), "plugin/maxRotVelocity",
         "must be > 0 rad/s, got " + format_number(v.rotor.max_rot_velocity));
  if (const XMLElement* j = p.element->FirstChildElement("jointName")) v.rotor.joint = trim(j->GetText());
  if (const XMLElement* r = p.element->FirstChildElement("reversible")) {
    const std::string t = trim(r->GetText());
    if (t == "true" || t == "1") {
      v.rotor.reversible = true;
    } else if (!(t == "false" || t == "0")) {
      fail(p.file, r->GetLineNum(), "plugin/reversible", "expected true or false, got \"" + t + "\"");
    }
  }
  // Rotor drag: optional, as in both Gazebo plugins, which then apply their defaults
  // (kGazeboDefault*, sdf_model.hpp); a given value must be a finite number >= 0.
  const std::string who = " (motor plugin of link " + v.rotor.link + (v.rotor.joint.empty() ? "" : ", joint " + v.rotor.joint) + ")";
  const auto drag_term = [&](const char* n, double gazebo_default, const char* unit) {
    const std::string key = std::string("plugin/") + n;
    const XMLElement* e = p.element->FirstChildElement(n);
    if (!e) {
      v.defaulted.push_back("motorNumber " + std::to_string(v.rotor.motor_number) + " (" + v.rotor.link + ") " + n +
                            " = " + format_shortest(gazebo_default));
      return gazebo_default;
    }
    double x = 0;
    try {
      x = parse_number(trim(e->GetText()), p.file, e->GetLineNum(), key);
    } catch (const ImportError& err) {
      throw ImportError(err.what() + who);
    }
    if (!(x >= 0)) fail(p.file, e->GetLineNum(), key, "must be >= 0 " + std::string(unit) + ", got " + format_shortest(x) + who);
    return x;
  };
  v.rotor.rotor_drag_coefficient = drag_term("rotorDragCoefficient", kGazeboDefaultRotorDragCoefficient, "N s/m per rad/s");
  v.rotor.rolling_moment_coefficient =
      drag_term("rollingMomentCoefficient", kGazeboDefaultRollingMomentCoefficient, "N s per rad/s");
  return v;
}

/// A rotor on a tilt arm: a joint that is not fixed between base_link and the rotor link's own
/// (spin) joint. ImportError naming that joint.
void refuse_tilting(const Collected& c, const SdfRotor& r, const std::string& plugin_file, int plugin_line) {
  const auto bare = [](const std::string& n) {
    const size_t k = n.rfind("::");
    return k == std::string::npos ? n : n.substr(k + 2);
  };
  const auto parent_joint = [&](const std::string& child) -> const Joint* {
    for (const Joint& j : c.joints)
      if (j.child == child || bare(j.child) == bare(child)) return &j;
    return nullptr;
  };
  const Joint* spin = parent_joint(r.link);
  if (!spin) return;
  std::string at = spin->parent;
  for (size_t steps = 0; steps <= c.joints.size() && bare(at) != "base_link"; ++steps) {
    const Joint* j = parent_joint(at);
    if (!j) return;
    if (j->type != "fixed")
      fail(j->file, j->line, "joint " + j->name,
           "tilting rotor: the link " + r.link + " of motorNumber " + std::to_string(r.motor_number) + " (plugin at " +
               plugin_file + ":" + std::to_string(plugin_line) + ") hangs on this " + (j->type.empty() ? "untyped" : j->type) +
               " joint between " + j->parent + " and " + j->child +
               ", a tilt arm or tilt servo: ftmr imports fixed rotor axes only (to import the rotor at the pose in the "
               "file, make this joint type=\"fixed\")");
    at = j->parent;
  }
}

void assemble(const Collected& c, const std::string& path, SdfModel& m) {
  // Body frame B: base_link's axes at its centre of mass.
  const auto base = std::find_if(c.links.begin(), c.links.end(), [](const Link& l) { return l.name == "base_link"; });
  if (base == c.links.end()) fail(path, 0, "base_link", "no link named base_link (the vehicle body) in the model");
  if (!base->inertial) fail(base->file, base->line, "link base_link/inertial", "required element is missing (mass, inertia)");
  const Inertial& in = *base->inertial;
  if (!(in.mass > 0)) fail(base->file, base->line, "link base_link/inertial/mass", "must be > 0 kg, got " + format_number(in.mass));
  Pose X_MB = base->X_ML;
  X_MB.translation() = base->X_ML * in.pose.translation();
  m.mass = in.mass;
  const Mat3 R = in.pose.linear();
  m.inertia = R * in.inertia * R.transpose();
  const double lmin = Eigen::SelfAdjointEigenSolver<Mat3>(m.inertia, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
  if (!(lmin > 0))
    fail(base->file, base->line, "link base_link/inertial/inertia",
         "must be positive definite, got smallest eigenvalue " + format_number(lmin));

  if (c.plugins.empty())
    fail(path, 0, "plugin", "no MulticopterMotorModel plugin in the model (nothing produces thrust)");
  std::vector<std::optional<PluginValues>> by_number(kMaxRotors);
  int count = 0;
  for (const Plugin& p : c.plugins) {
    PluginValues v = read_plugin(p);
    const auto link = std::find_if(c.links.begin(), c.links.end(), [&](const Link& l) { return l.name == v.rotor.link; });
    if (link == c.links.end())
      fail(p.file, v.link_line, "plugin/linkName", "plugin without its link: no link named \"" + v.rotor.link + "\" in the model");
    auto& slot = by_number[static_cast<size_t>(v.rotor.motor_number)];
    if (slot)
      fail(p.file, v.number_line, "plugin/motorNumber",
           std::to_string(v.rotor.motor_number) + " used twice (also at " + slot->file + ":" +
               std::to_string(slot->number_line) + ")");
    const Pose X_BR = X_MB.inverse() * link->X_ML;
    v.rotor.position_B = X_BR.translation();
    v.rotor.axis_B = (X_BR.linear() * Vec3::UnitZ()).normalized();
    refuse_tilting(c, v.rotor, p.file, p.line);
    slot = v;
    ++count;
  }
  for (int k = 0; k < count; ++k)
    if (!by_number[static_cast<size_t>(k)])
      fail(path, 0, "plugin/motorNumber",
           "motor numbers must be 0.." + std::to_string(count - 1) + " for " + std::to_string(count) +
               " motor plugins; " + std::to_string(k) + " is missing");
  for (int k = 0; k < count; ++k) {
    const PluginValues& v = *by_number[static_cast<size_t>(k)];
    m.rotors.push_back(v.rotor);
    m.defaulted.insert(m.defaulted.end(), v.defaulted.begin(), v.defaulted.end());
  }
}

}  // namespace

bool SdfOptions::IsValid(std::string* why) const {
  if (max_include_depth < 0 || max_include_depth > 64) {
    if (why) *why = "max_include_depth: expected 0..64, got " + std::to_string(max_include_depth);
    return false;
  }
  return true;
}

SdfModel load_sdf_model(const std::string& path, const SdfOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("SdfOptions: " + why);
  return parse_sdf_model(read_import_file(path), path, options);
}

SdfModel parse_sdf_model(std::string_view text, const std::string& path, const SdfOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("SdfOptions: " + why);
  const Resolver resolver{options};
  Collected c;
  SdfModel m;
  m.source = path;
  c.files.push_back(path);
  {
    XMLDocument& doc = parse_xml(c, std::string(text), path);
    const XMLElement* root = doc.RootElement();
    if (root && std::string(root->Name()) == "robot") {
      m.format = "urdf";
      collect_urdf(root, path, c);
    } else {
      m.format = "sdf";
      std::error_code ec;
      std::vector<std::string> stack = {fs::weakly_canonical(path, ec).string()};
      collect_sdf_root(root, path, std::nullopt, Pose::Identity(), 0, stack, resolver, c, true);
    }
  }
  m.model_name = c.model_name;
  m.files = c.files;
  m.warnings = c.warnings;
  try {
    assemble(c, path, m);
  } catch (const ImportError& e) {
    if (c.warnings.empty()) throw;
    std::string skipped;
    for (const std::string& w : c.warnings) skipped += "\n  " + w;
    throw ImportError(std::string(e.what()) + "\n  (skipped includes, which may hold what is missing:" + skipped + ")");
  }
  return m;
}

}  // namespace ftmr::import
