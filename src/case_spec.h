// The description of one cable system and one simulation, as read from a case file
// (docs/case-format.md). Plain data with defaults: every number is SI and `double`;
// fitted coefficients are turned into scalars of type T in src/cable_system.h.
//
// Conventions (docs/model.md §0): plane x-y, y up, water surface y = 0; arc length s is
// unstretched, s = 0 at the sphere, s = lambda(t) at the prescribed ("top") end, which
// is the winch, the ship or an anchor pin. lambda_dot > 0 is payout.
#pragma once

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace cablefit {

using Vec2 = std::array<double, 2>;

enum class ConstitutiveLaw { kPaper, kLinear };     // "P": Te = EA(1 - 1/e); "L": EA(e - 1)
enum class Compression { kSmooth, kZero, kAllow };  // how Te < 0 is treated (model.md §5)
enum class SphereNode { kWeak, kStrong };           // model.md §2 step 6
enum class LengthReference { kUnstretched, kStretched };
enum class WinchKind { kFixed, kRamp, kTable };
enum class RampShape { kCosine, kSmoothStep, kLinear };
enum class TopMotionKind { kFixed, kHarmonic, kTable, kRamp };
enum class InitialKind { kStatic, kPinnedStatic, kHeldStatic, kStraight };
enum class IntegratorKind { kRk4, kBs3, kAbm4, kSdirk3 };
enum class CtConvention { kSurfaceArea, kDiameter };
// How the cross-section follows the stretch e (mooring.md §3): kPoisson, volume conserved,
// d = d0 e^-1/2 (the rubber and nylon lines, model.md §1.1); kNone, d = d0 (a chain: its
// links stretch, their steel does not thin).
enum class Thinning { kPoisson, kNone };
// The area Cm refers to: the displaced area (the cable's volume per length) or the disc of
// the hydrodynamic diameter d0 (the two differ for a chain: a factor 2.8 on Lindahl's).
enum class AddedMassArea { kDisplaced, kDiameterDisc };
// What the cable is made as, for which handbook coefficients apply to it (reports/): a
// round cable, rope or wire (the cylinder's), or a chain of studless or stud links. The
// model does not use it: a chain's geometry is in its diameters and areas.
enum class CableConstruction { kRound, kStudlessChain, kStudlinkChain };
// The condition at the s = 0 end (mooring.md §2); the s = lambda end is always prescribed.
enum class EndKind { kSphere, kAnchor };
inline const char* EndName(EndKind kind) { return kind == EndKind::kSphere ? "sphere" : "anchor"; }

inline constexpr double kNotGiven = std::numeric_limits<double>::quiet_NaN();
inline bool IsGiven(double x) { return !std::isnan(x); }

struct CableSpec {
  double diameter_m = kNotGiven;            // unstretched diameter d0
  double mass_per_length_kg_m = kNotGiven;  // in air, per unstretched length
  // If given, the cable is a water-saturated braid of fibres of this density:
  // m = m_dry + rho (a - m_dry / rho_fibre) (model.md §8).
  double saturated_fibre_density_kg_m3 = kNotGiven;
  double EA_N = kNotGiven;  // E times the unstretched area
  double Cn = kNotGiven;    // normal drag, force/length = 1/2 rho Cn d |u_n| u_n
  // Tangential drag in the surface-area convention, force/length = 1/2 rho Ct pi d |u_t| u_t.
  // A case file that gives Ct in the diameter convention is converted on reading (/pi).
  double Ct = kNotGiven;
  CtConvention ct_convention_in_file = CtConvention::kSurfaceArea;
  double Cm = kNotGiven;  // normal added-mass coefficient
  // The area that displaces water, per unstretched length (buoyancy, mooring.md §3); not
  // given: the disc of diameter_m. A chain's is its steel's, m / rho_steel, and its
  // diameter_m is the hydrodynamic one (drag, seabed contact).
  double displaced_area_m2 = kNotGiven;
  AddedMassArea added_mass_area = AddedMassArea::kDisplaced;
  Thinning thinning = Thinning::kPoisson;
  CableConstruction construction = CableConstruction::kRound;
};

struct SphereSpec {
  double diameter_m = kNotGiven;
  double mass_kg = kNotGiven;  // in air; derived from weight_in_water_N if that was given
  double weight_in_water_N = kNotGiven;  // (M - rho Vs) g; positive sinks
  double CD = kNotGiven;                 // drag, force = 1/2 rho CD pi R^2 |u| u
  double CLm = kNotGiven;                // added-mass coefficient
};

// A fixed point holding the s = 0 end: the cable's end is pinned there at rest.
struct AnchorSpec {
  Vec2 position_m = {kNotGiven, kNotGiven};
};

struct WaterSpec {
  double density_kg_m3 = 1000.0;
  double gravity_m_s2 = 9.81;
  Vec2 current_m_s = {0.0, 0.0};  // uniform, steady
  // The still-water level. Given: the line may leave the water there (mooring.md §5: no
  // buoyancy, drag or added mass above it, a submerged fraction smoothed over one
  // diameter across it). Not given: the whole line is submerged (every case before the
  // mooring line), whatever its y.
  double surface_y_m = kNotGiven;
};

// A flat floor y = y_m under the line (mooring.md §4), per unit unstretched length with
// penetration delta = y_m - y: normal f_y = k d delta_+ - c v_y [delta > 0] (delta_+ and the
// indicator smoothed, C1, over smoothing_m), friction f_x = -mu k d delta_+ tanh(v_x / v_c).
struct SeabedSpec {
  bool present = false;                   // [seabed] given
  double y_m = kNotGiven;                 // the floor's elevation
  double stiffness_Pa_per_m = 3e9;        // k (Moody's value; times d0 per unit length)
  double damping_ratio = 1.0;             // of the contact spring on the line's mass and added mass
  double friction = 0.0;                  // mu, Coulomb
  double friction_velocity_m_s = 0.01;    // v_c of the tanh regularisation
  double smoothing_m = kNotGiven;         // not given: 1/10 of the static penetration w / (k d0)
};

struct WinchSpec {
  double initial_length_m = kNotGiven;
  LengthReference length_reference = LengthReference::kUnstretched;
  LengthReference speed_reference = LengthReference::kUnstretched;
  WinchKind kind = WinchKind::kFixed;
  // kRamp: rest until start_s, then the speed rises to speed_m_s over rise_time_s.
  double speed_m_s = 0.0;  // signed: > 0 payout, < 0 reel-in
  double start_s = 0.0;
  double rise_time_s = 0.0;
  RampShape shape = RampShape::kCosine;
  // kTable: speed samples, interpolated by a cubic spline; speed is 0 before the first
  // sample's time only if the first sample is 0 (otherwise an error).
  std::vector<double> table_time_s;
  std::vector<double> table_speed_m_s;
  // "<file>:<line>:<col>: winch.<key>" of the key that sets the motion (the table, else
  // kind), for the checks made after reading (src/initial_state.cc); "" for a spec built in code.
  std::string source_key;
};

struct TopMotionSpec {
  TopMotionKind kind = TopMotionKind::kFixed;
  Vec2 position_m = {0.0, 0.0};  // position at rest (kFixed, kHarmonic mean position)
  // kHarmonic: U(t) = position + R(t - start) amplitude_i sin(2 pi (t - start)/period + phase_i)
  // per axis i for t >= start, position before. R = 1 without a ramp (then the phases must
  // be 0 or pi, so that U is continuous at start); with ramp_s > 0, R(tau) =
  // (1 - cos(pi tau / ramp_s))/2 up to ramp_s, then 1, and any phases (a circle: 90 and
  // 180 degrees) start smoothly from rest.
  Vec2 amplitude_m = {0.0, 0.0};
  double period_s = kNotGiven;
  Vec2 phase_rad = {0.0, 0.0};
  double ramp_s = 0.0;
  double start_s = 0.0;
  // kRamp: a tow from rest at `position`: the velocity V S((t - start)/rise_time) with the
  // winch's ramp shapes S (cosine, smoothstep, linear), V after; U = position + int V S.
  Vec2 velocity_m_s = {0.0, 0.0};
  double rise_time_s = 0.0;
  RampShape shape = RampShape::kCosine;
  // kTable: samples of U(t), cubic-spline interpolated.
  std::vector<double> table_time_s;
  std::vector<double> table_x_m;
  std::vector<double> table_y_m;
  // As WinchSpec::source_key, for [top].
  std::string source_key;
};

struct InitialSpec {
  InitialKind kind = InitialKind::kStatic;
  // kPinnedStatic: the sphere is held at this point and the cable hangs in equilibrium.
  // kStraight: a straight line at rest from the top to this point.
  Vec2 sphere_position_m = {kNotGiven, kNotGiven};
  // kHeldStatic: a horizontal force holds the sphere at this x; y is free.
  double sphere_x_m = kNotGiven;
  // kStraight: if given, the uniform effective tension of the line (sets its stretch;
  // sphere_position_m then only sets its direction). Otherwise the stretch follows from
  // the distance between the top and sphere_position_m.
  double tension_N = kNotGiven;
};

struct ModelOptions {
  ConstitutiveLaw law = ConstitutiveLaw::kPaper;
  Compression compression = Compression::kSmooth;
  // delta of the smooth law Te = EA delta softplus(eps/delta), eps = Te_law/EA. Not given:
  // 1e-3 times the static strain scale (|Ws| + |w| lambda0)/EA, so that the law is exact
  // to exp(-1000) when taut and the rubber and nylon cases need no tuning (model.md §5).
  double smooth_strain_scale = kNotGiven;
  double axial_damping_Ns = 0.0;  // Kelvin-Voigt c_v de/dt, added before compression handling
  // The damping force c_v de/dt also acts in a slack segment (added after compression
  // handling, as MoorDyn does): a slack stretch is then still dissipative, which keeps a
  // chain's snap from amplifying round-off (docs/mooring.md, "The slack phase").
  bool axial_damping_when_slack = false;
  bool rotation_term = true;      // added-mass rotation term (model.md §1.2)
  SphereNode sphere_node = SphereNode::kWeak;
};

struct NumericsSpec {
  int nodes = 10;  // N = n + 1 LGL nodes, ends included, when elements = 1 and degree is not given
  int elements = 1;  // K spectral elements (mooring.md §1)
  int degree = 0;    // p per element; 0: nodes - 1 (one element, today's discretisation)
  int Degree() const { return degree > 0 ? degree : nodes - 1; }
  IntegratorKind integrator = IntegratorKind::kRk4;
  double duration_s = kNotGiven;
  double step_s = kNotGiven;  // fixed step; not given: from the stability estimate
  double safety = 0.8;        // fraction of the explicit stability limit
  double rtol = 1e-6;         // adaptive schemes
  double atol = 1e-9;
};

struct OutputSpec {
  double sample_interval_s = 0.01;
};

// An input file as it was read, for provenance records: its role ("case", "table"), its
// path as given and the SHA-256 of the bytes read.
struct InputDigest {
  std::string role;
  std::string path;
  std::string sha256;
};

struct CaseSpec {
  std::string name;         // [case] name
  std::string description;  // [case] description
  std::string source_path;  // the file it was read from ("" if built in code)
  std::string source_text;  // the file's text, recorded in outputs
  std::vector<InputDigest> inputs;  // the case file, then its CSV tables (empty if built in code)
  CableSpec cable;
  EndKind end0 = EndKind::kSphere;  // [sphere] or [anchor] at s = 0
  SphereSpec sphere;                // end0 == kSphere
  AnchorSpec anchor;                // end0 == kAnchor
  WaterSpec water;
  SeabedSpec seabed;
  WinchSpec winch;
  TopMotionSpec top;
  InitialSpec initial;
  ModelOptions model;
  NumericsSpec numerics;
  OutputSpec output;
};

}  // namespace cablefit
