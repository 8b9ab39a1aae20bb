#pragma once
// Step 3, Mesh: the mesher (the paper's structured box mesh, or CGAL from the labels) and its parameters,
// then the quality report with the histogram of dihedral angles.
#include <QWidget>
#include <vector>

#include "needlesteer/engine/tet_mesh.hpp"
#include "needlesteer/io/files/case_file.hpp"
#include "needlesteer/io/meshing/meshing.hpp"

class QCheckBox;
class QComboBox;
class QLabel;
class QPushButton;
class QSpinBox;

namespace QtCharts {
class QChartView;
class QBarSet;
}  // namespace QtCharts

namespace needlesteer::ui {

class MeshPanel : public QWidget {
  Q_OBJECT
 public:
  explicit MeshPanel(QWidget* parent = nullptr);

  io::CaseParameters parameters(io::CaseParameters base) const;
  void setParameters(const io::CaseParameters& parameters);
  void showQuality(const io::MeshQuality* quality);
  bool colourByQuality() const;

  QComboBox* mesherBox() const { return mesher_; }
  QPushButton* meshButton() const { return mesh_; }
  QLabel* qualityLabel() const { return quality_; }
  // The histogram's bar values, as shown (one per 10° bin).
  std::vector<double> histogramValues() const;

 signals:
  void meshRequested();
  void colouringChanged();

 private:
  QComboBox* mesher_ = nullptr;
  QSpinBox* targetTets_ = nullptr;
  QSpinBox* cells_[3] = {nullptr, nullptr, nullptr};
  QPushButton* mesh_ = nullptr;
  QLabel* quality_ = nullptr;
  QCheckBox* colour_ = nullptr;
  QtCharts::QChartView* chart_ = nullptr;
  QtCharts::QBarSet* bars_ = nullptr;
};

// The smallest dihedral angle of each element (degrees), to colour the mesh by quality.
std::vector<double> minDihedralPerTet(const engine::TetMesh& mesh);

}  // namespace needlesteer::ui
