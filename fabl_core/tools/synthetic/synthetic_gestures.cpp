#include "fabl_core/synthetic/synthetic_gestures.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include "fabl_core/errors.hpp"

namespace fabl_core
{

namespace
{

constexpr double kFrameRate = 30.0;
constexpr int kBaseFrames = 50;   // a gesture at speed 1

enum Joint {head, neck, torso, r_shoulder, r_elbow, r_hand, l_shoulder, l_elbow, l_hand, r_hip, r_knee, r_foot, l_hip,
  l_knee, l_foot, kJoints};

double smoothstep(double t) {t = std::clamp(t, 0.0, 1.0); return t * t * (3 - 2 * t);}

/// Hand position relative to its shoulder for the moving arm, as (forward, outward, up), at phase t in [0, 1].
Eigen::Vector3d hand_path(SyntheticGesture g, double t, double a)
{
  const Eigen::Vector3d rest(0.02, 0.05, -0.55), up(0.0, 0.10, 0.55);
  const Eigen::Vector3d chest(0.38 * a, -0.05, -0.02), tilt(0.36 * a, -0.18 * a, -0.10), low(0.52 * a, 0.02, -0.22);
  switch (g) {
    case SyntheticGesture::right_arm_up: case SyntheticGesture::left_arm_up:
      return rest + (up - rest) * smoothstep(t / 0.8) * a;
    case SyntheticGesture::right_arm_down: case SyntheticGesture::left_arm_down:
      return up + (rest - up) * smoothstep(t / 0.8);
    case SyntheticGesture::right_pour: case SyntheticGesture::left_pour: {
        if (t < 0.3) {return rest + (chest - rest) * smoothstep(t / 0.3);}
        if (t < 0.7) {return chest + (tilt - chest) * std::sin(M_PI * (t - 0.3) / 0.4);}
        return chest + (rest - chest) * smoothstep((t - 0.7) / 0.3);
      }
    case SyntheticGesture::right_serve: case SyntheticGesture::left_serve: {
        if (t < 0.4) {return rest + (low - rest) * smoothstep(t / 0.4);}
        if (t < 0.6) {return low;}
        return low + (rest - low) * smoothstep((t - 0.6) / 0.4);
      }
    default: return rest;
  }
}

bool moves_right(SyntheticGesture g) {return static_cast<int>(g) < kSyntheticActions && static_cast<int>(g) % 2 == 0;}

}  // namespace

const char * to_string(SyntheticGesture g)
{
  static const char * const names[] = {"right arm up", "left arm up", "right pour", "left pour", "right serve",
    "left serve", "right arm down", "left arm down", "idle", "random"};
  return names[static_cast<int>(g)];
}

SyntheticSubject synthetic_subject(std::uint32_t seed)
{
  std::mt19937 rng(seed * 7919u + 17u);
  auto u = [&](double lo, double hi) {return std::uniform_real_distribution<double>(lo, hi)(rng);};
  SyntheticSubject s;
  s.height = u(1.55, 1.95);
  s.arm_scale = u(0.92, 1.08);
  s.speed = u(0.8, 1.25);
  s.amplitude = u(0.85, 1.1);
  s.noise = u(0.002, 0.006);
  s.jitter = u(0.005, 0.015);
  s.depth = u(1.2, 1.7);
  return s;
}

SkeletonSequence synthesize_gesture(SyntheticGesture g, const SyntheticSubject & s, std::uint32_t seed)
{
  std::mt19937 rng(seed * 104729u + static_cast<unsigned>(g) * 31u + 5u);
  std::normal_distribution<double> noise(0.0, s.noise);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double speed = s.speed * (0.9 + 0.2 * u(rng));
  const double amp = s.amplitude * (0.92 + 0.16 * u(rng));
  const int frames = std::max(20, static_cast<int>(std::lround(kBaseFrames / speed)));
  const double k = s.height / 1.75;
  const double upper = 0.30 * k * s.arm_scale, fore = 0.28 * k * s.arm_scale;
  const double drift_phase = 2 * M_PI * u(rng), sway_phase = 2 * M_PI * u(rng);
  // Random motion: each hand follows a sum of slow sinusoids.
  double rp[6];
  for (double & p : rp) {p = 2 * M_PI * u(rng);}

  SkeletonSequence out;
  out.joint_count = kJoints;
  out.positions.resize(frames, 3 * kJoints);
  for (int f = 0; f < frames; ++f) {
    const double t = static_cast<double>(f) / (frames - 1);
    // Body frame: forward = -x (towards the camera), right = +y, up = +z.
    const Eigen::Vector3d base(s.depth + s.jitter * std::sin(drift_phase + 2.1 * t), s.jitter * std::cos(drift_phase + 1.3 * t),
      0.01 * std::sin(sway_phase + 3.0 * t));
    auto P = [&](double fwd, double right, double up_) {return Eigen::Vector3d(base.x() - fwd * k, base.y() + right * k, base.z() + up_ * k);};
    Eigen::Vector3d J[kJoints];
    J[torso] = P(0, 0, 0);
    J[neck] = P(0, 0, 0.22);
    J[head] = P(0, 0, 0.44);
    J[r_shoulder] = P(0, 0.16, 0.22);
    J[l_shoulder] = P(0, -0.16, 0.22);
    J[r_hip] = P(0, 0.10, -0.22);
    J[l_hip] = P(0, -0.10, -0.22);
    J[r_knee] = P(0.01, 0.10, -0.66);
    J[l_knee] = P(0.01, -0.10, -0.66);
    J[r_foot] = P(0, 0.10, -1.08);
    J[l_foot] = P(0, -0.10, -1.08);
    for (int side = 0; side < 2; ++side) {   // 0 right, 1 left
      const bool right = side == 0;
      const double sign = right ? 1.0 : -1.0;   // outward
      Eigen::Vector3d rel;
      if (g == SyntheticGesture::random) {
        rel = Eigen::Vector3d(0.15 + 0.15 * std::sin(rp[3 * side] + 4.0 * t), 0.05 + 0.12 * std::sin(rp[3 * side + 1] + 3.0 * t),
          -0.3 + 0.25 * std::sin(rp[3 * side + 2] + 2.5 * t));
      } else if (g == SyntheticGesture::idle || moves_right(g) != right) {
        rel = hand_path(SyntheticGesture::idle, t, amp) + Eigen::Vector3d(0.01 * std::sin(sway_phase + 5 * t), 0, 0);
      } else {
        rel = hand_path(g, t, amp);
      }
      const Eigen::Vector3d shoulder = right ? J[r_shoulder] : J[l_shoulder];
      const Eigen::Vector3d hand_off(-rel.x() * k * s.arm_scale, sign * rel.y() * k * s.arm_scale, rel.z() * k * s.arm_scale);
      Eigen::Vector3d hand = shoulder + hand_off;
      // Elbow: halfway, pushed outward and back so that both bones keep their lengths approximately.
      const double d = std::min(hand_off.norm(), upper + fore - 1e-6);
      const double bend = std::sqrt(std::max(0.0, upper * upper - 0.25 * d * d));
      const Eigen::Vector3d elbow = shoulder + 0.5 * hand_off + bend * Eigen::Vector3d(0.3, sign * 0.95, 0.0).normalized();
      J[right ? r_elbow : l_elbow] = elbow;
      J[right ? r_hand : l_hand] = hand;
    }
    for (int j = 0; j < kJoints; ++j) {
      for (int a = 0; a < 3; ++a) {out.positions(f, 3 * j + a) = J[j](a) + noise(rng);}
    }
    out.timestamps.push_back(f / kFrameRate);
  }
  return out;
}

void append_sequence(SkeletonSequence & a, const SkeletonSequence & b)
{
  if (a.joint_count == 0) {
    a = b;
    return;
  }
  const auto n = a.positions.rows();
  a.positions.conservativeResize(n + b.positions.rows(), Eigen::NoChange);
  a.positions.bottomRows(b.positions.rows()) = b.positions;
  for (Eigen::Index t = 0; t < b.positions.rows(); ++t) {a.timestamps.push_back(static_cast<double>(n + t) / kFrameRate);}
}

void write_baxter_sequence(const SkeletonSequence & s, const std::string & path)
{
  std::ofstream out(path);
  if (!out) {throw FablError("cannot write " + path);}
  char line[128];
  for (int f = 0; f < s.frames(); ++f) {
    for (int j = 0; j < s.joint_count; ++j) {
      const auto p = s.position(f, j);
      std::snprintf(line, sizeof(line), "%d %d %.4f %.4f %.4f\n", f + 1, j + 1, p.x(), p.y(), p.z());
      out << line;
    }
  }
  if (!out) {throw FablError("failed writing " + path);}
}

}  // namespace fabl_core
