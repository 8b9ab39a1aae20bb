#pragma once
// The live plots of the Guide step (QtCharts): tip error against depth, the controller's commands per
// second, and the constraint forces (controller |λ|, plant |λ|, tip contact) against time.
#include <QWidget>
#include <vector>

#include "needlesteer/io/guidance/guidance_session.hpp"

namespace QtCharts {
class QChart;
class QLineSeries;
class QValueAxis;
}  // namespace QtCharts

namespace needlesteer::ui {

class GuidePlots : public QWidget {
  Q_OBJECT
 public:
  explicit GuidePlots(QWidget* parent = nullptr);

  void append(const std::vector<io::GuidancePlotPoint>& points);
  void clear();
  int pointCount() const { return count_; }
  // The series, for tests: 0 tip error (mm vs mm), 1 commands/s, 2 controller |λ|, 3 plant |λ|, 4 contact.
  QtCharts::QLineSeries* series(int i) const { return series_[static_cast<size_t>(i)]; }

 private:
  struct Chart {
    QtCharts::QChart* chart = nullptr;
    QtCharts::QValueAxis *x = nullptr, *y = nullptr;
    double xMax = 0, yMax = 0;
  };
  Chart makeChart(const QString& title, const QString& xTitle, const QString& yTitle);
  void grow(Chart& c, double x, double y);

  std::array<Chart, 3> charts_;
  std::array<QtCharts::QLineSeries*, 5> series_{};
  int count_ = 0;
};

}  // namespace needlesteer::ui
