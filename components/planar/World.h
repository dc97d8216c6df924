#pragma once
// Planar ground (after PlanarMechanics.Parts.Fixed).
//  Fixed: frame.x = x0, frame.y = y0, frame.phi = phi0 (3 equations). The flows frame.fx,
//         frame.fy, frame.tau [N, N.m] are the force and torque the connected mechanism
//         applies to the ground (world frame); the ground's reaction on the mechanism is
//         their negative.
//         Parameters x0, y0 [m], phi0 [rad].
//
// Gravity: there is no world component holding it. Every Body / PointMass has its own
// parameter g [m/s2] (default 9.81), acting along -y of the world frame. Override each body's
// g (e.g. "link1.body.g") to change it, or pass it to the constructor.

#include "components/interfaces/Frame.h"

namespace acausim::components::planar {

/// Standard gravity [m/s2], the default of every body's parameter g (along -y).
inline constexpr double standardGravity = 9.81;

class Fixed : public Component {
 public:
  explicit Fixed(std::string name, double x0 = 0.0, double y0 = 0.0, double phi0 = 0.0);
  Frame frame;
  Expression x0, y0, phi0;
};

}  // namespace acausim::components::planar
