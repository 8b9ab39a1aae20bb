#pragma once
// The 3D view: a VTK render window inside a Qt widget, with the items of the current case.
// Units: everything is drawn in LPS millimetres, the image frame. Volumes, surfaces, markers, trajectories
// and the crosshair are given in mm (as io gives them); tetrahedral meshes are given in metres (the
// engine's SI TetMesh, as io::meshLabelImage returns it) and converted here.
#include <Eigen/Core>
#include <QColor>
#include <QImage>
#include <QPointF>
#include <QString>
#include <QWidget>
#include <map>
#include <memory>
#include <optional>
#include <vector>
#include <vtkSmartPointer.h>

#include "needlesteer/engine/tet_mesh.hpp"
#include "needlesteer/io/meshing/meshing.hpp"
#include "needlesteer/io/imaging/volume.hpp"

class QVTKOpenGLNativeWidget;
class vtkActor;
class vtkGenericOpenGLRenderWindow;
class vtkOrientationMarkerWidget;
class vtkProp;
class vtkRenderer;
class vtkScalarBarActor;
class vtkVolume;

namespace needlesteer::ui {

class SceneView : public QWidget {
  Q_OBJECT
 public:
  explicit SceneView(QWidget* parent = nullptr);
  ~SceneView() override;

  // Shows the foam block (sizes in metres, drawn in millimetres) and a straight needle in front of it.
  // Clears the case first.
  void showDemoScene();

  // CT volume rendering (vtkSmartVolumeMapper: GPU ray casting where OpenGL allows, Mesa llvmpipe
  // included; CPU ray casting otherwise) with a CT transfer function: air clear, foam a faint amber,
  // soft tissue pink, bone and metal white. nullptr removes it. The view keeps the volume alive
  // (the rendering reads its voxels without copying them).
  void showVolume(std::shared_ptr<const io::Volume> volume);
  // A triangle surface (mm). One surface per name: showing a name again replaces it.
  void showSurface(const io::SurfaceMesh& surface, QColor colour, double opacity,
                   const QString& name = QStringLiteral("tissue"));
  void removeSurface(const QString& name);
  // The tetrahedral mesh (metres), its outer faces with edges. With per-element values (one per tet) the
  // elements are coloured by a lookup table (red = lowest … green = highest) and a scalar bar titled
  // `valueName` is shown.
  void showTetMesh(const engine::TetMesh& mesh, const std::vector<double>* perElementValue = nullptr,
                   const QString& valueName = tr("min dihedral (°)"));
  // Markers as 2 mm spheres (mm, LPS).
  // The model's supports (its fixed nodes) [mm], as small orange spheres; empty: none shown.
  void showSupports(const std::vector<Eigen::Vector3d>& mm);
  void showMarkers(const std::vector<Eigen::Vector3d>& mm);
  // The planned path as a tube (mm) and its control points as spheres.
  void showTrajectory(const std::vector<Eigen::Vector3d>& mm, const std::vector<Eigen::Vector3d>& controlPointsMm);
  // Three axis-parallel lines through the point (mm), across the volume (or 60 mm without one).
  void setCrosshair(const Eigen::Vector3d& mm);
  // Removes everything of the case (volume, surfaces, mesh, markers, trajectory, crosshair, demo items).
  void clearCase();

  // The live items of the Guide and Replay steps (scene_view_live.cpp), all in metres: the deformed foam
  // (rest mesh + current node positions) coloured by von Mises stress [Pa] on a fixed blue → red scale
  // from 0 to `stressScale` (a fixed scale: colours mean the same from frame to frame), the needle, the
  // desired trajectory in the deformed foam and the target. The VTK pipeline is built once per mesh; a
  // frame only moves its points and changes its values, so updates keep up with 30 frames a second.
  void showLiveState(const engine::TetMesh& rest, const Eigen::Matrix3Xd& positions,
                     const std::vector<double>& vonMises, double stressScale,
                     const std::vector<Eigen::Vector3d>& needle, const std::vector<Eigen::Vector3d>& trajectory,
                     const Eigen::Vector3d& target);
  void clearLiveState();
  bool hasLiveState() const { return live_ != nullptr; }
  // Frames rendered by showLiveState since the view was made (for the frame-rate readout).
  long liveFramesRendered() const { return liveFrames_; }
  void resetCamera();
  // Renders now and returns the frame exactly as shown (used for screenshots and GUI tests).
  QImage grabFrame();
  vtkRenderer* renderer() const;
  vtkVolume* volumeProp() const;

  // When on, a left click (no drag) picks the foam (surfaces, tet mesh, volume) under the mouse and emits
  // pointClicked; a left drag still turns the camera. When off, the mouse only drives the camera.
  void setPlacementEnabled(bool enabled);
  bool placementEnabled() const { return placement_; }
  // The point (LPS mm) of the shown surfaces, tet mesh or volume under a display position (VTK's
  // display coordinates: pixels from the bottom left of the render window), or nothing there.
  // Markers, trajectory, control points and crosshair are not picked.
  std::optional<Eigen::Vector3d> pickAt(double displayX, double displayY) const;
  // The render widget (mouse events go to it).
  QWidget* renderWidget() const;

 signals:
  void pointClicked(const Eigen::Vector3d& lpsMm);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

  static constexpr double kMarkerRadiusMm = 1.0;
  static constexpr double kTrajectoryRadiusMm = 0.6;
  static constexpr double kControlPointRadiusMm = 1.5;
  static constexpr double kSupportRadiusMm = 0.8;

 private:
  void render();
  void setProp(vtkSmartPointer<vtkProp>& slot, vtkSmartPointer<vtkProp> prop);
  bool caseEmpty() const;

  QVTKOpenGLNativeWidget* vtkWidget_ = nullptr;
  vtkSmartPointer<vtkGenericOpenGLRenderWindow> renderWindow_;
  vtkSmartPointer<vtkRenderer> renderer_;
  vtkSmartPointer<vtkOrientationMarkerWidget> axes_;

  std::shared_ptr<const io::Volume> volumeData_;
  vtkSmartPointer<vtkVolume> volume_;
  std::map<QString, vtkSmartPointer<vtkProp>> surfaces_;
  vtkSmartPointer<vtkProp> tetMesh_;
  vtkSmartPointer<vtkScalarBarActor> scalarBar_;
  vtkSmartPointer<vtkProp> markers_;
  vtkSmartPointer<vtkProp> supports_;
  vtkSmartPointer<vtkProp> trajectory_;
  vtkSmartPointer<vtkProp> controlPoints_;
  vtkSmartPointer<vtkProp> crosshair_;
  std::vector<vtkSmartPointer<vtkProp>> demo_;
  bool placement_ = false;
  struct LiveItems;
  std::unique_ptr<LiveItems> live_;
  long liveFrames_ = 0;
  bool pressed_ = false;  // a left press seen in placement mode, not yet released
  QPointF pressPos_;
};

}  // namespace needlesteer::ui
