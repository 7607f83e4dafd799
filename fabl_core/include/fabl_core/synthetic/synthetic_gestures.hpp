#pragma once
/// @file synthetic_gestures.hpp
/// A synthetic OpenNI-15 person performing the 8 serving-drinks gestures, idle and random motion, so that
/// the demo can train and replay without the real recordings. Subjects differ in height, limb lengths,
/// speed, amplitude, noise and tracker jitter; everything is deterministic from a seed. Coordinates as in
/// the Baxter data: x depth (the person ~1.4 m from the camera, forward is -x), y lateral (the subject's
/// right is +y), z up, metres, 30 Hz.

#include <cstdint>
#include <string>
#include <vector>

#include "fabl_core/skeleton/skeleton_sequence.hpp"

namespace fabl_core
{

/// The first 8 are the Baxter data's actions 1..8, in that order.
enum class SyntheticGesture : int
{
  right_arm_up = 0, left_arm_up, right_pour, left_pour, right_serve, left_serve, right_arm_down, left_arm_down,
  idle, random,
};
constexpr int kSyntheticActions = 8;
const char * to_string(SyntheticGesture g);

struct SyntheticSubject
{
  double height{1.75};      ///< metres
  double arm_scale{1.0};    ///< limb lengths relative to the height's average
  double speed{1.0};        ///< 1: a gesture takes about 1.7 s
  double amplitude{1.0};    ///< how far the hands travel
  double noise{0.004};      ///< per-joint measurement noise, metres
  double jitter{0.01};      ///< slow tracker drift of the whole skeleton, metres
  double depth{1.4};        ///< distance from the camera
};

/// A subject drawn from @p seed (different seeds, different people).
SyntheticSubject synthetic_subject(std::uint32_t seed);

/// One performance of @p gesture by @p subject; @p seed varies the repetition.
SkeletonSequence synthesize_gesture(SyntheticGesture gesture, const SyntheticSubject & subject, std::uint32_t seed);

/// Frames of @p b appended to @p a (timestamps continue at 30 Hz).
void append_sequence(SkeletonSequence & a, const SkeletonSequence & b);

/// Writes @p s in the Baxter format (`frame joint x y z`, joints 1..15).
/// @throws FablError when the file cannot be written.
void write_baxter_sequence(const SkeletonSequence & s, const std::string & path);

}  // namespace fabl_core
