#pragma once
// Dynamic equivalence toolkit (thesis chapters 2-5, appendices A and B): plain functions on
// plain values. Nothing here builds equations; models use these numbers to size components.
//
// Conventions: SI units throughout (kg, m, s, rad, N, N.m); planar vectors in the world
// frame; angles CCW from +x unless a function says otherwise; inertias are about the axis
// normal to the plane. "Equivalent" means same mass, same centre of mass and same moment of
// inertia (thesis §3.1, statements 1-3).
//
// Printed-text errors this file corrects (see ../shared/THESIS_GUIDE.md, "Known errors"):
//  - 5.2/5.3, 5.5/5.6, 5.8/5.9 print the same formula for m1 and m2; m1 has r_CP in the
//    numerator and m2 has r_CM, as 3.4-3.5.
//  - 5.19 prints m_leg r_j^2 for the leg's mass term; 5.20's numbers use r_k (the distance
//    from the ankle to m_leg1, r_j being from m_leg1 to the hip). We use r_k.
//  - 5.20 prints omega = 3.2536 (copied from 5.17); Table 5.3's values give 1.0328 rad/s.
//  - Table 5.1: thigh mass 0.1 M = 4.5 kg but printed 6.3 kg (choice below); shin radius of
//    gyration printed 0.0302 S, the robot value 0.1114 m is 0.302 S. The thigh length printed
//    as 0.4312 m is not 0.245 H = 0.3675 m (second choice below).
//  - 2.9/2.19: the LIPM is x'' - (g/y_h) x = 0.

#include <vector>

namespace acausim::equivalence {

struct Vec2 {
  double x = 0.0, y = 0.0;  // [m]
};
Vec2 operator+(Vec2 a, Vec2 b);
Vec2 operator-(Vec2 a, Vec2 b);
Vec2 operator*(double s, Vec2 a);
double norm(Vec2 a);

inline constexpr double standardGravity = 9.81;  // [m/s2]

// ------------------------------------------------------------------ rigid bodies, chains

/// Mass properties of a planar body or of a whole chain in one configuration.
struct MassProperties {
  double mass = 0.0;     // m [kg]
  Vec2 centreOfMass;     // [m]
  double inertia = 0.0;  // about the centre of mass [kg.m2]
};

/// Moment of inertia about any point (parallel axes): I_cm + m |p - r_cm|^2 [kg.m2].
double inertiaAbout(const MassProperties& body, Vec2 point);

/// Two point masses equivalent to a planar rigid body (eqs 3.1-3.6, A.1-A.12).
/// m1 sits at the chosen reference point, at r1 = |reference - CoM| from the centre of mass;
/// m2 sits at the centre of percussion, at r2 = I_cm/(m r1) (3.6, A.10) from the centre of
/// mass on the FAR side (A.2 balances the first moments, so the offsets from the CoM are
/// opposite: p2 - CoM = -(r2/r1)(p1 - CoM); A.7/A.8 give the components' magnitudes).
/// m1 = m r2/(r1 + r2) (3.4, A.11), m2 = m r1/(r1 + r2) (3.5, A.12).
/// Throws std::invalid_argument when the reference is the centre of mass (r1 = 0) or m <= 0.
struct TwoMassEquivalent {
  double m1 = 0.0, m2 = 0.0;  // [kg]
  Vec2 p1, p2;                // positions of m1 (= the reference) and m2 (centre of percussion) [m]
  double r1 = 0.0, r2 = 0.0;  // distances of m1 and m2 from the centre of mass [m]
  /// r1 + r2: distance from the reference to the centre of percussion [m]
  double percussionDistance() const { return r1 + r2; }
};
TwoMassEquivalent twoMassEquivalent(const MassProperties& body, Vec2 reference);

/// Mass properties of a set of rigid parts (a kinematic chain in a given configuration,
/// §3.1.3, B.25-B.28): m = sum m_i, m r_cm = sum m_i r_i, I_cm = sum (I_i + m_i |r_i - r_cm|^2).
MassProperties combine(const std::vector<MassProperties>& parts);

/// Centre of percussion of a body or chain about a reference point (3.6 / B.29 / 4.2):
/// the point on the line from the reference through the CoM at distance
/// I_ref/(m r) = r + I_cm/(m r) from the reference, r = |CoM - reference|.
Vec2 centreOfPercussion(const MassProperties& body, Vec2 reference);

/// A uniform or anthropometric segment placed in a configuration: the proximal joint at
/// `proximal`, the segment's axis at `angle` [rad] (proximal to distal, CCW from +x).
struct Segment {
  double mass = 0.0;               // [kg]
  double length = 0.0;             // proximal to distal joint [m]
  double comFromProximal = 0.0;    // distance of the CoM from the proximal joint [m]
  double radiusOfGyration = 0.0;   // about the CoM [m]; inertia = m k^2
};
struct PlacedSegment {
  MassProperties properties;
  Vec2 proximal, distal;  // joint positions [m]
};
PlacedSegment place(const Segment& segment, Vec2 proximal, double angle);

// ------------------------------------------------------------------ chapter 4

/// Equivalent inverted pendulum of a biped about its centre of pressure (eqs 4.1-4.2):
///   l = (I_cm + m r^2)/(m r)  (4.2, I_cm + m r^2 = I about the CoP), m_e = m r / l (4.1),
/// r = |CoM - CoP|; the rest, m - m_e, sits at the CoP (Fig 4.1's undrawn second mass).
struct EquivalentPendulum {
  double me = 0.0;          // m_e [kg]
  double length = 0.0;      // l [m]
  double r = 0.0;           // CoP to CoM [m]
  double massAtPivot = 0.0; // m - m_e [kg]
  Vec2 bob;                 // position of m_e [m]
};
EquivalentPendulum equivalentPendulum(const MassProperties& robot, Vec2 centreOfPressure);

/// PD gains for a critically damped joint (eqs 4.8-4.13, 4.18-4.19): settling in 7 time
/// constants, omega0 = 7/t_settle (4.9), kp = I omega0^2 (4.11/4.18), kd = 2 sqrt(kp I)
/// (4.13/4.19, zeta = 1 in 4.12). The swing leg uses t_settle = c t_s (4.6, 4.11); the
/// stance leg t_settle = t_s (4.18).
struct PdGains {
  double kp = 0.0;      // [N.m/rad]
  double kd = 0.0;      // [N.m.s/rad]
  double omega0 = 0.0;  // [rad/s]
};
PdGains criticallyDampedGains(double inertia, double settlingTime);
PdGains swingLegGains(double legInertia, double c, double stepPeriod);   // 4.11, 4.13
PdGains stanceLegGains(double robotInertia, double stepPeriod);          // 4.18, 4.19
/// zeta = kd / (2 sqrt(kp I)) (4.12).
double dampingRatio(double kp, double kd, double inertia);

// ------------------------------------------------------------------ chapter 5

/// One group (HAT, leg) reduced about the hip (5.1-5.9): rCM = |CoM - hip|,
/// rCP = I_cm/(m rCM) (5.1/5.4/5.7, measured from the CoM), m1 = m rCP/(rCM + rCP) at the
/// hip, m2 = m rCM/(rCM + rCP) at distance rCM + rCP from the hip (corrected 5.2/5.3 etc.).
struct GroupEquivalent {
  double mass = 0.0, rCM = 0.0, rCP = 0.0;  // [kg], [m], [m]
  double m1 = 0.0, m2 = 0.0;                // [kg]
  Vec2 position;                            // of m2 [m]
  double distance() const { return rCM + rCP; }  // hip to m2 [m] (Table 5.3's r_j)
};
/// The four point masses model about the hip: the three groups' m2 plus
/// m_h = m1^l1 + m1^l2 + m1^b at the hip (5.10).
struct FourMassModel {
  GroupEquivalent hat, stanceLeg, swingLeg;
  double hipMass = 0.0;  // m_h [kg]
  Vec2 hip;
};
GroupEquivalent groupEquivalent(const MassProperties& group, Vec2 hip);
FourMassModel fourMassModel(const MassProperties& hat, const MassProperties& stanceLeg, const MassProperties& swingLeg, Vec2 hip);

/// Undamped natural frequency and period of a decoupled joint with gain kp:
/// omega = sqrt(kp / I), T = 2 pi / omega (5.13-5.21).
struct JointOscillation {
  double inertia = 0.0;  // [kg.m2]
  double omega = 0.0;    // [rad/s]
  double period = 0.0;   // [s]
};
/// A hip joint moving one point mass m at r_j: I = m r_j^2 (5.13 HAT, 5.16 swing leg).
JointOscillation hipJointOscillation(double kp, double mass, double rj);
/// The stance ankle moving m_hip at r_j + r_k and m_leg1 at r_k (5.19 as computed in 5.20:
/// I = m_hip (r_j + r_k)^2 + m_leg1 r_k^2).
JointOscillation ankleJointOscillation(double kp, double hipMass, double legMass, double rj, double rk);
JointOscillation oscillation(double kp, double inertia);

/// Table 5.1 (Winter's anthropometrics, M = 45 kg, H = 1.5 m by default).
enum class ThighMass {
  Winter,   // 0.1 M = 4.5 kg: segments add to M (what Table 5.3's 44.75 kg points to)
  Printed,  // 6.3 kg as printed (its inertia 0.1222 kg.m2 was computed from it); adds to 48.6 kg
};
enum class ThighLength {
  Printed,  // 0.4312 m as printed (the robot values r_CM = 0.2445 m, k = 0.1392 m use it)
  Winter,   // 0.245 H = 0.3675 m, the dimensionless value the table also prints
};
struct AnthropometricSegment {
  double mass = 0.0;              // [kg]
  double radiusOfGyration = 0.0;  // about the CoM [m]
  double inertia = 0.0;           // m k^2 about the CoM [kg.m2]
  double length = 0.0;            // S [m]
  double comDistance = 0.0;       // Table 5.1's r_CM [m]: from the DISTAL joint for thigh,
                                  // shin and foot, from the PROXIMAL (hip) end for the HAT
  Segment segment() const;        // as a Segment (comFromProximal converted)
  bool comFromDistal = true;
};
struct WinterBody {
  AnthropometricSegment thigh, shin, foot, hat;
  double footLength = 0.0;  // 0.152 H [m]
  double totalMass = 0.0;   // HAT + 2 (thigh + shin + foot) [kg]
  ThighMass thighMassChoice = ThighMass::Winter;
};
/// The shin's radius of gyration is 0.302 S (the printed 0.0302 S is a typo).
WinterBody winterTable51(ThighMass thighMass = ThighMass::Winter, ThighLength thighLength = ThighLength::Printed,
                         double bodyMass = 45.0, double height = 1.5);

// ------------------------------------------------------------------ chapter 2

/// Capture point of the inverted pendulum (2.17-2.18): r_c = v sqrt(h/g + v^2/(4 g^2))
/// [m] ahead of the CoM's ground projection, for CoM speed v [m/s] at height h [m].
double invertedPendulumCapturePoint(double speed, double height, double g = standardGravity);
/// Orbital energy of the LIPM x'' - (g/h) x = 0 (2.20): E = xdot^2/2 - g x^2/(2 h) [m2/s2].
double lipmOrbitalEnergy(double x, double xdot, double height, double g = standardGravity);
/// Capture point of the LIPM (2.21-2.22): x_cap = xdot sqrt(h/g) [m] ahead of the CoM; the
/// pendulum stepping there has zero orbital energy on the stable eigenvector and comes to rest.
double lipmCapturePoint(double xdot, double height, double g = standardGravity);

/// Rimless wheel on a slope (2.23-2.32, McGeer): spoke half-angle alpha0 [rad], slope gamma
/// [rad], radius of gyration r_gyr as a fraction of the leg length l [m].
///   eta = (cos 2 alpha0 + r_gyr^2)/(1 + r_gyr^2)                       (2.25)
///   sigma^2 = 1/(1 + r_gyr^2)                                          (2.29)
///   Omega0 = sqrt(4 gamma alpha0 sigma^2 eta^2 / (1 - eta^2))          (2.31)
///   exp(sigma tau0) = (gamma + alpha0 + Omega0/(sigma eta)) / (gamma - alpha0 + Omega0/sigma)  (2.32)
/// (2.31-2.32 are small-angle results of 2.30, in units of sqrt(l/g)); v = 2 l alpha0 / tau0 (2.28).
struct RimlessWheel {
  double eta = 0.0, sigma = 0.0;
  double omega0Dimensionless = 0.0, tau0Dimensionless = 0.0;
  double omega0 = 0.0;  // [rad/s], the angular speed at the start of a step
  double tau0 = 0.0;    // [s], the step period
  double speed = 0.0;   // (2.28) [m/s]
};
RimlessWheel rimlessWheel(double alpha0, double gamma, double radiusOfGyration, double legLength, double g = standardGravity);

}  // namespace acausim::equivalence
