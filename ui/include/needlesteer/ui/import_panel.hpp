#pragma once
// Step 1, Import: the demo phantom, an image file or a DICOM folder; a folder's series in a table
// (patient, study, series, description, slices) to choose from; what was imported, with its warnings.
#include <QWidget>
#include <vector>

#include "needlesteer/io/imaging/image_import.hpp"

class QLabel;
class QPushButton;
class QTableWidget;

namespace needlesteer::ui {

class ImportPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ImportPanel(QWidget* parent = nullptr);

  void setSeries(const QString& folder, const std::vector<io::DicomSeriesInfo>& series);
  void setSummary(const QString& html);
  QString folder() const { return folder_; }
  // The UID of the selected row, empty when none.
  QString selectedSeriesUid() const;
  QTableWidget* seriesTable() const { return table_; }
  QPushButton* importSeriesButton() const { return importSeries_; }

 signals:
  void demoRequested();
  void openFileRequested();
  void openFolderRequested();
  void importSeriesRequested(const QString& folder, const QString& seriesUid);

 private:
  QTableWidget* table_ = nullptr;
  QPushButton* importSeries_ = nullptr;
  QLabel* summary_ = nullptr;
  QString folder_;
  std::vector<io::DicomSeriesInfo> series_;
};

}  // namespace needlesteer::ui
