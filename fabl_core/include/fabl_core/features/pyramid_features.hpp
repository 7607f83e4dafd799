#pragma once
/// @file pyramid_features.hpp
/// The project's default recipe: the same four modalities as FABL's, normalised by body size and
/// summarised over a temporal pyramid (the whole sequence, its halves, its quarters, ...) by the mean and
/// the spread of every value, so that the order of motion in time counts. The vector keeps FABL's
/// modality x joint structure, so the structured norms still select modalities and body parts.
///
/// Per frame t and joint j, with s the body size (median over frames of the mean joint distance to the torso):
///  (1) pose            (p_j(t) - p_torso(t)) / s
///  (2) velocity        (p_j(t+1) - p_j(t-1)) / (2 s), one-sided at the ends
///  (3) displacement    (p_j(t) - p_j(0)) / s
///  (4) reach           |p_j(t) - p_torso(t)| / s
/// and with second_moments, two more, the products of each joint's axes (xy, xz, yz) of
///  (5) pose products     pose_x pose_y, pose_x pose_z, pose_y pose_z
///  (6) velocity products velocity_x velocity_y, ... (of the central differences)
/// whose segment means are the joint's second moments: the direction of a movement (a diagonal, a
/// circle, a wave in one plane), which the per-axis means and deviations of a linear model do not see;
/// and with angular_momentum as well, the one mixed moment of pose and velocity they lack,
///  (7) angular momentum  (pose(t) - mean pose) x velocity(t), about the joint's mean pose over the
///                        sequence: each segment's mean only (twice the area its track sweeps per frame)
/// A circle sweeps area in one sense all the time; a line drawn to and fro, an X or a wave sweeps almost
/// none: the products see the plane of a movement, this its turning. It follows all the others in the
/// vector: joint, axis (yz - zy, zx - xz, xy - yx), segment, means only.
/// and with direction_histograms as well (also one of the second moments),
///  (8) direction histograms  per joint and plane (xy, xz, yz), the length of the velocity's projection
///                        split between the two nearest of 8 directions (kDirectionBins) by its angle
///                        (direction_histograms()):
///                        each segment's mean only, the histogram of oriented displacements (Gowayyed et
///                        al., IJCAI 2013) weighted by speed. A tick, an X and a circle drawn in one plane
///                        have much the same second moments; the directions they move in, and how long in
///                        each, tell them apart. Joint, plane, direction, segment, means only, after (7).
/// With couplings (pairs of mirrored joints, right and left), one more, after all of these:
///  (9) left-right couplings  pose_r,a pose_l,a and velocity_r,a velocity_l,a per axis a of each pair
///                        (about the torso, scaled by 1 / s^2), each segment's mean and deviation (no
///                        extremes)
/// Their means are the second moments between the two sides: whether two limbs move together (a clap, a
/// push with both hands, a jump) or against each other (walking, jogging, a throw), which the per-joint
/// values of a linear model do not see. The modality's features group with the pair's right joint. Layout:
/// the pose couplings of every pair, then the velocity couplings, each by pair, axis, segment, mean and
/// deviation.
/// With extremes, each segment's minimum and maximum of every value follow its mean and deviation: how
/// high a hand rises, how far a foot reaches, which a mean and a spread blur when the movement is brief.
/// Layout: modality, joint, axis, segment (level by level), then mean and standard deviation (then
/// minimum and maximum).

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fabl_core/features/group_structure.hpp"
#include "fabl_core/features/histogram_features.hpp"
#include "fabl_core/skeleton/joint_layout.hpp"
#include "fabl_core/skeleton/skeleton_sequence.hpp"

namespace fabl_core
{

/// Below this median body size (metres) the skeleton is degenerate (all joints on the torso): no scaling then.
constexpr double kPyramidMinBodySize = 1e-6;
/// Mean joint speeds (body sizes per frame) below this count as this: a still window's jitter is not
/// magnified without bound.
constexpr double kPyramidMinMeanSpeed = 1e-6;

/// The factor PyramidRecipe::speed_exponent puts on the velocities (already scaled by 1 / body size):
/// max(mean speed, kPyramidMinMeanSpeed)^-exponent, the mean speed being @p summed_speed (|velocity| summed
/// over @p frames frames and over the joints but the torso of @p joints) over their count. The one formula
/// of the batch and streaming features.
double pyramid_speed_factor(double summed_speed, int frames, int joints, double exponent);

/// Modalities of the pyramid recipe with second moments: the four of FABL, then the products.
constexpr int kPyramidModalityCount = kModalityCount + 2;
/// The angular momentum's modality (PyramidRecipe::angular_momentum), after the products.
constexpr int kAngularMomentumModality = kPyramidModalityCount;

/// Directions of modality (8) per plane of a joint's velocity (8: 45 degrees apart).
constexpr int kDirectionBins = 8;
/// Modality (8)'s values per joint and frame: 3 planes of kDirectionBins.
constexpr int kDirectionsPerJoint = 3 * kDirectionBins;

/// Modality (8) of one frame: per joint of @p velocity [3J] and plane (xy, xz, yz), the length r of the
/// projection (a, b) split between the directions k and k + 1 (mod 8) either side of it, direction k at
/// angle atan2(b, a) = -pi + k pi / 4 (0: -a, 2: -b, 4: +a, 6: +b): r (1 - f) and r f, the others 0. The share
/// f grows from 0 to 1 across the octant as the ratio of the smaller to the larger of |a| and |b| does (the
/// tangent of the angle from the octant's axis; exact at every multiple of 45 degrees). Into @p out
/// [kDirectionsPerJoint J], joint, plane, direction. Continuous in the velocity; r scales with it.
void direction_histograms(const double * velocity, int joints, double * out);

/// A joint and its mirror image (right, left), indices of the sequence's joints.
using JointPair = std::pair<int, int>;

struct PyramidRecipe
{
  int levels{3};   ///< 3: 1 + 2 + 4 = 7 segments
  bool second_moments{false};   ///< modalities (5) and (6)
  bool extremes{false};         ///< each segment's minimum and maximum too (the CLI's default recipe has them)
  /// With second_moments, modality (7) too, the segment means of the angular momentum (no effect without
  /// them: it is one of the second moments, chosen with them). True in the CLI's recipes; false in the
  /// struct and in model files without the key.
  bool angular_momentum{false};
  /// With second_moments, modality (8) too, the direction histograms' segment means (chosen with them, as
  /// angular_momentum). True in the CLI's recipes; false in the struct and in model files without the key.
  bool direction_histograms{false};
  /// Modality (9), the left-right couplings of these pairs of mirrored joints (empty: none). FablModel fills
  /// it from its layout's mirrors (mirrored_joint_pairs()); model files say only whether it is there.
  std::vector<JointPair> couplings;
  /// Speed normalisation: every value made of the velocities (their statistics, products, couplings, the
  /// angular momentum and the direction histograms) is computed from the velocities divided by the
  /// sequence's (window's) mean joint speed to this power: 0, none (the struct's value, and model files
  /// without the key); 1, the speed divided out entirely; the CLI's recipes 0.25. See pyramid_speed_factor().
  double speed_exponent{0.0};

  /// @throws ConfigError naming the setting.
  void validate() const;
  int segments() const {return (1 << levels) - 1;}
  int modalities() const {return modalities_before_couplings() + (has_couplings() ? 1 : 0);}
  bool has_couplings() const {return !couplings.empty();}
  /// The left-right couplings' modality, the last (when has_couplings()).
  int coupling_modality() const {return modalities_before_couplings();}
  /// Name of modality @p m in reports (modality_name() of the four and the second moments).
  std::string modality_name(int m) const;
  /// Whether modality (7) is in the features: angular_momentum and second_moments.
  bool has_angular_momentum() const {return second_moments && angular_momentum;}
  /// Whether modality (8) is in the features: direction_histograms and second_moments.
  bool has_direction_histograms() const {return second_moments && direction_histograms;}
  /// The direction histograms' modality (when has_direction_histograms()): after the angular momentum's.
  int direction_modality() const {return has_angular_momentum() ? kAngularMomentumModality + 1 : kPyramidModalityCount;}
  /// Statistics per value and segment: mean and deviation (and minimum and maximum).
  int statistics() const {return extremes ? 4 : 2;}
  /// joints * (3 + 3 + 3 + 1 [+ 3 + 3]) * segments * statistics [+ joints * 3 * segments]
  /// [+ joints * 24 * segments] [+ pairs * (3 + 3) * segments * 2]
  int dimension(int joints) const;
  /// The angular momentum's features, [joints * 3 * segments] (0 without it); they follow the uniform ones.
  int angular_momentum_dimension(int joints) const {return has_angular_momentum() ? joints * 3 * segments() : 0;}
  /// The direction histograms' features, [joints * kDirectionsPerJoint * segments] (0 without them); they
  /// follow the angular momentum's.
  int direction_dimension(int joints) const
  {
    return has_direction_histograms() ? joints * kDirectionsPerJoint * segments() : 0;
  }
  /// The left-right couplings' features (0 without them); they come last.
  int coupling_dimension() const {return static_cast<int>(couplings.size()) * 6 * segments() * 2;}

private:
  int modalities_before_couplings() const
  {
    if (has_direction_histograms()) {return direction_modality() + 1;}
    return has_angular_momentum() ? kAngularMomentumModality + 1 : second_moments ? kPyramidModalityCount : kModalityCount;
  }
};

/// Window positions [begin, end) of segment @p part of 2^@p level of @p frames frames: a short sequence
/// repeats frames rather than leaving a segment empty. The one cut of the batch and streaming features.
void pyramid_segment(int frames, int level, int part, int & begin, int & end);

/// The mirrored pairs (right, left) among @p joints (ascending layout indices; empty: all of @p layout's),
/// as indices into @p joints, by right joint: PyramidRecipe::couplings of a model on those joints.
std::vector<JointPair> mirrored_joint_pairs(const JointLayout & layout, const std::vector<int> & joints);

/// @throws InvalidInput for an empty or invalid sequence, or a coupling pair that is not two of its joints.
Eigen::VectorXd pyramid_features(const SkeletonSequence & sequence, int torso, const PyramidRecipe & recipe);

GroupStructure pyramid_feature_groups(const PyramidRecipe & recipe, int joints);

}  // namespace fabl_core
