#pragma once
// CorotationalTetraForceField: the tissue model of paper Section III-A, linear tetrahedra (eq. 2) in a
// co-rotational frame (eq. 3-4) with the stiffness-warping tangent R K0 R^T (eq. 11).
//
// The element rotation is the polar factor of the deformation gradient F = Ds Dm^-1. It is computed by
// a scaled Newton iteration warm-started from the previous rotation and, for an inverted or nearly flat
// element, from a 3x3 SVD as U V^T with the column of U of the smallest singular value flipped when
// det F < 0: a proper rotation, a restoring force and no NaN. F does not depend on the order of the
// element's nodes, hence neither does R (unlike SOFA's `large` Gram-Schmidt frame).
//
// Positions are 3 x N (node-major xyz); a Map over a 3N state vector binds without a copy.
// Force and tangent vectors are 3N, node n at rows 3n..3n+2.
#include <Eigen/Sparse>
#include <array>
#include <vector>

#include "needlesteer/engine/elastic_material.hpp"
#include "needlesteer/engine/result.hpp"
#include "needlesteer/engine/tet_mesh.hpp"
#include "needlesteer/engine/types.hpp"

namespace needlesteer::engine {

// The tissue's tangent. material: R K0 Rᵀ (eq. 11, the paper's stiffness warping). full: the derivative of
// the co-rotational force itself, R K0 Rᵀ plus the terms of the rotation's change (the polar factor's
// derivative, δR = R [ω]×, (tr S I − S) ω = 2 axial(skew(Rᵀ δF))): the consistent tangent that Newton
// steps need on a foam that rotates under load (docs/mechanics.md). Symmetric; not always positive definite.
enum class TissueTangent { material, full };

class CorotationalTetraForceField {
 public:
  using Positions = Eigen::Ref<const Eigen::Matrix3Xd>;

  // Validates the mesh and the materials; every region used by the mesh needs a material.
  static Result<CorotationalTetraForceField> create(const TetMesh& rest,
                                                    std::vector<ElasticMaterial> perRegion);

  int elementCount() const { return static_cast<int>(elements_.size()); }
  int nodeCount() const { return rest_.nodeCount(); }
  int dofCount() const { return 3 * nodeCount(); }
  const TetMesh& restMesh() const { return rest_; }
  const Mat3& rotation(int e) const { return elements_[static_cast<size_t>(e)].rotation; }
  double restVolume(int e) const { return elements_[static_cast<size_t>(e)].volume; }
  // K0 = V B^T D B of paper eq. (2), in the rest frame, node-major (a, xyz).
  const Mat12& restStiffness(int e) const { return restStiffness_[static_cast<size_t>(e)]; }
  // Elements with det F <= 0 at the last updateRotations().
  int invertedElementCount() const { return invertedCount_; }

  // Polar rotation of every element at the current positions (eq. 3). Allocation-free. An element
  // with non-finite positions keeps its previous rotation.
  void updateRotations(const Positions& x);
  // The rotations are part of the simulation state: updateRotations() warm-starts from them, so a
  // restored scene must restore them too to replay bit for bit.
  std::vector<Mat3> rotations() const;
  void copyRotations(std::vector<Mat3>& out) const;  // the same into out, reusing its storage
  Status setRotations(const std::vector<Mat3>& rotations);

  // f += restoring elastic force -R K0 (R^T x_e - x0_e) per element, with the stored rotations (eq. 4).
  void addForce(const Positions& x, Eigen::Ref<Eigen::VectorXd> f) const;
  // The same force at the x of the last updateRotations(x), from the stretch sym(RᵀF) that the update
  // computed: no second pass over the positions (the free motion of every step).
  void addForceAtLastRotations(Eigen::Ref<Eigen::VectorXd> f) const;

  // Appends scale * R K0 R^T per element (eq. 11) as triplets at rows/columns shifted by dofOffset.
  void addStiffness(std::vector<Eigen::Triplet<double>>& triplets, double scale = 1.0,
                    int dofOffset = 0) const;

  // The allocation-free path: a 3N x 3N matrix with every 3x3 node block of the mesh graph (the
  // diagonal included, values zero), created once, then refilled by assembleInto() every step.
  Eigen::SparseMatrix<double> stiffnessPattern() const { return pattern_; }
  // Overwrites the values of `k` (which must have the pattern of stiffnessPattern()) with
  // scale * sum_e G R K0 R^T G^T (TissueTangent::material) or of the elements' full tangents, at the
  // rotations and stretches of the last updateRotations(). Fails without touching `k` if its size or
  // pattern differ.
  Status assembleInto(Eigen::SparseMatrix<double>& k, double scale = 1.0,
                      TissueTangent tangent = TissueTangent::material) const;
  // Element e's full tangent −∂f_e/∂x_e (12 × 12, node-major), at its last rotation and stretch. An element
  // whose rotation derivative is singular (tr S I − S, an inverted or flattened element) gets R K0 Rᵀ.
  Mat12 fullTangent(int e) const;

  // Co-rotated linear stress of element e in the world frame: R D(sym(R^T F) - I) R^T [Pa].
  Mat3 stress(int e, const Positions& x) const;
  // Von Mises stress per element [Pa], with the stored rotations.
  std::vector<double> vonMisesStress(const Positions& x) const;

 private:
  struct Element {
    std::array<int, 4> nodes{};
    Eigen::Matrix<double, 3, 4> grad;  // columns: rest gradients of the 4 shape functions [1/m]
    Mat3 rotation = Mat3::Identity();
    Mat3 stretch = Mat3::Identity();  // sym(RᵀF) at the last updateRotations() (NaN: F was not finite)
    double volume = 0.0;
    double lambda = 0.0;
    double mu = 0.0;
  };

  CorotationalTetraForceField() = default;
  Mat3 deformationGradient(const Element& el, const Positions& x) const;
  Mat3 localStress(const Element& el, const Positions& x) const;  // D(sym(R^T F) - I), rest frame
  static Mat3 stressOfStretch(const Element& el, const Mat3& stretch);  // D(stretch - I)
  // f += the element's share of eq. (4) for its co-rotated (rest-frame) stress.
  static void addElementForce(const Element& el, const Mat3& localStress, Eigen::Ref<Eigen::VectorXd> f);

  TetMesh rest_;
  std::vector<Element> elements_;
  std::vector<Mat12> restStiffness_;
  Eigen::SparseMatrix<double> pattern_;
  // Index in valuePtr() of entry (3 a, 3 b) of block (a, b) of each element (16 per element), and the
  // entry count of each column of a node, which separates columns 3n, 3n+1 and 3n+2 of a block.
  std::vector<std::array<int, 16>> blockOffset_;
  std::vector<int> columnStride_;
  int invertedCount_ = 0;
};

}  // namespace needlesteer::engine
