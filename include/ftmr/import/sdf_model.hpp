#pragma once
// Gazebo SDF models (and expanded URDF) -> ftmr rotors and rigid body. Details and the frame
// argument: docs/importers.md ("Gazebo SDF").
//
// Read from the model (tinyxml2):
//   * <link name="base_link">: <inertial> <mass> (kg), <inertia> ixx..izz (kg m^2), its <pose>
//     (centre of mass in the link); the ftmr body frame B is base_link's frame moved to the centre
//     of mass (Gazebo is z up, x forward, y left: FLU, as ftmr);
//   * every <plugin> named "...MulticopterMotorModel" (gz-sim; also the Gazebo-classic
//     "gazebo_motor_model" file): <linkName>, <motorNumber> (0..n-1, each once),
//     <turningDirection> cw|ccw, <motorConstant> (N/(rad/s)^2, > 0), <momentConstant> (m, >= 0),
//     <maxRotVelocity> (rad/s, > 0), <reversible> (Gazebo classic; true/false, default false: a
//     reversible rotor's thrust takes both signs). Max thrust = motorConstant * maxRotVelocity^2 N, moment ratio
//     = momentConstant; rotor drag (docs/rotor-drag.md): <rotorDragCoefficient> (N s/m per rad/s,
//     >= 0) and <rollingMomentCoefficient> (N s per rad/s, >= 0), each optional: where absent, the
//     value both Gazebo plugins then apply (kGazeboDefault* below) is used and listed in
//     SdfModel::defaulted;
//   * the rotor link's <pose> "x y z roll pitch yaw" (model frame, R = Rz(yaw) Ry(pitch) Rx(roll),
//     degrees="true" honoured): position = its origin, axis = its +z, both expressed in B.
//   * <include merge="true"><uri>model://NAME</uri>[<pose>]</include>: NAME/model.sdf (or the file
//     NAME/model.config names, or NAME/NAME.sdf, as PX4-SITL_gazebo-classic lays models out) found
//     in the first directory of the model path that has it (or a path relative to the including
//     file, or file:///abs); the included model is placed at the include's <pose>, else at its own
//     <pose>. At most SdfOptions::max_include_depth levels; a file that includes itself (directly
//     or not) is refused. An include that cannot be resolved, and a nested (not merged) include
//     without motor plugins (a sensor such as model://gps), is skipped and listed in
//     SdfModel::warnings; an error the model then has (no base_link, no plugin, a plugin without
//     its link) lists the skipped includes. A Jinja template (*.jinja, or a directory holding only
//     NAME.sdf.jinja) is refused with the command that renders it.
//   * <joint> (type, parent, child): a rotor link whose chain of joints up to base_link has a
//     joint that is not fixed other than the rotor's own spin joint (a tilt arm, a tilt servo) is
//     refused: ftmr imports fixed rotor axes only.
// URDF (<robot>): links placed by the chain of <joint><origin xyz rpy> from base_link, inertial
// from base_link's <inertial> (<origin>, <mass value>, <inertia ixx=...>), the same plugins inside
// <gazebo> elements.
// Refused (ImportError "<file>:<line>: <element>: <condition>"): a Jinja template, malformed XML
// (tinyxml2's line), no <model>/<robot>, no base_link or no inertial, a not-merged include or a
// nested <model> with motor plugins, an include too deep or cyclic, a tilting rotor, a plugin
// whose link does not exist ("plugin without its link"), a missing or bad plugin value, duplicate
// or missing motor numbers, fewer than one motor plugin, a pose relative_to another frame, an
// unsupported rotation format. Where includes were skipped, the error lists them.
#include <string>
#include <string_view>
#include <vector>

#include "ftmr/core/airframe.hpp"
#include "ftmr/import/import_error.hpp"

namespace ftmr::import {

/// What gz-sim's MulticopterMotorModel (src/systems/multicopter_motor_model/MulticopterMotorModel.cc,
/// members rotorDragCoefficient, rollingMomentCoefficient) and Gazebo classic's gazebo_motor_model
/// (PX4-SITL_gazebo-classic include/gazebo_motor_model.h, kDefaultRotorDragCoefficient,
/// kDefaultRollingMomentCoefficient) apply when the plugin leaves the element out.
inline constexpr double kGazeboDefaultRotorDragCoefficient = 1.0e-4;      ///< N s/m per rad/s
inline constexpr double kGazeboDefaultRollingMomentCoefficient = 1.0e-6;  ///< N s per rad/s

/// Work limits of one model import (docs/limits.md), checked as the files are read: an include
/// tree re-reads a file once per include, so a few small files can expand geometrically.
inline constexpr int kMaxSdfFiles = 256;                            ///< files parsed (the model and every include)
inline constexpr unsigned long long kMaxSdfBytes = 16ull << 20;     ///< bytes parsed over those files
inline constexpr int kMaxSdfElements = 2000;                        ///< links + joints + motor plugins

struct SdfOptions {
  std::vector<std::string> model_path;  ///< directories searched for model://NAME (in order); default none
  int max_include_depth = 8;            ///< nesting levels of <include> (>= 0; 0 = no include allowed)

  /// Returns false and a message ("max_include_depth: expected ..., got ...") in *why if invalid.
  bool IsValid(std::string* why) const;
};

/// One MulticopterMotorModel rotor, in the ftmr body frame B (FLU, origin at the centre of mass).
struct SdfRotor {
  int motor_number = 0;
  std::string link;
  std::string joint;               ///< <jointName> ("" if absent; messages only)
  Vec3 position_B = Vec3::Zero();  ///< m
  Vec3 axis_B = Vec3::UnitZ();     ///< unit, the link's +z
  Spin spin = Spin::kCW;           ///< turningDirection
  double motor_constant = 0;       ///< N/(rad/s)^2
  double max_rot_velocity = 0;     ///< rad/s
  double moment_ratio = 0;         ///< m (momentConstant)
  double rotor_drag_coefficient = 0;      ///< N s/m per rad/s (rotorDragCoefficient): D = -c_d |omega| v_perp
  double rolling_moment_coefficient = 0;  ///< N s per rad/s (rollingMomentCoefficient): M = -c_roll |omega| v_perp
  bool reversible = false;                ///< <reversible>true</reversible>: thrust sign(omega) k omega^2, both signs
  double max_thrust() const { return motor_constant * max_rot_velocity * max_rot_velocity; }  ///< N
};

struct SdfModel {
  std::string source;                  ///< the top file
  std::string model_name;              ///< <model name> / <robot name>
  std::string format;                  ///< "sdf" or "urdf"
  double mass = 0;                     ///< kg (base_link)
  Mat3 inertia = Mat3::Identity();     ///< kg m^2 about the centre of mass, axes of B
  std::vector<SdfRotor> rotors;        ///< ordered by motor number (rotors[k].motor_number == k)
  std::vector<std::string> files;      ///< every file read, the top one first
  /// Drag elements a motor plugin leaves out, in motor order, e.g. "motorNumber 0 (rotor_0)
  /// rotorDragCoefficient = 0.0001" (Gazebo's default, which the rotor then gets).
  std::vector<std::string> defaulted;
  /// Includes skipped (not resolvable, or a nested model without motor plugins: a sensor or an
  /// accessory whose mass is then not counted), e.g. "model.sdf:12: include model://gps: skipped: ...".
  std::vector<std::string> warnings;
};

/// Reads the model file at `path` (regular, at most kMaxImportFileBytes each) and its includes.
/// Throws ImportError (std::invalid_argument for invalid options).
SdfModel load_sdf_model(const std::string& path, const SdfOptions& options = {});

/// The same for the text of the top file; `path` names it in messages and anchors relative
/// include URIs (its directory).
SdfModel parse_sdf_model(std::string_view text, const std::string& path, const SdfOptions& options = {});

}  // namespace ftmr::import
