#include "needlesteer/ui/import_panel.hpp"

#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

namespace needlesteer::ui {

ImportPanel::ImportPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* demo = new QPushButton(tr("Open the demo phantom"), this);
  demo->setToolTip(tr("Generate the synthetic CT of the paper's foam block, thread and markers"));
  auto* file = new QPushButton(tr("Open image file…"), this);
  file->setToolTip(tr("NRRD, MetaImage, NIfTI or a single DICOM file"));
  auto* folder = new QPushButton(tr("Open DICOM folder…"), this);
  folder->setToolTip(tr("List the DICOM series of a folder and choose one"));
  connect(demo, &QPushButton::clicked, this, &ImportPanel::demoRequested);
  connect(file, &QPushButton::clicked, this, &ImportPanel::openFileRequested);
  connect(folder, &QPushButton::clicked, this, &ImportPanel::openFolderRequested);
  layout->addWidget(demo);
  layout->addWidget(file);
  layout->addWidget(folder);

  table_ = new QTableWidget(0, 5, this);
  table_->setHorizontalHeaderLabels({tr("Patient"), tr("Study"), tr("Series"), tr("Description"), tr("Slices")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->verticalHeader()->hide();
  layout->addWidget(new QLabel(tr("DICOM series in the folder:"), this));
  layout->addWidget(table_, 1);
  importSeries_ = new QPushButton(tr("Import the selected series"), this);
  importSeries_->setEnabled(false);
  importSeries_->setToolTip(tr("Select a series in the table first"));
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] {
    importSeries_->setEnabled(!selectedSeriesUid().isEmpty());
    importSeries_->setToolTip(selectedSeriesUid().isEmpty() ? tr("Select a series in the table first")
                                                           : tr("Import this series as the case's image"));
  });
  connect(importSeries_, &QPushButton::clicked, this, [this] { emit importSeriesRequested(folder_, selectedSeriesUid()); });
  connect(table_, &QTableWidget::cellDoubleClicked, this, [this] { emit importSeriesRequested(folder_, selectedSeriesUid()); });
  layout->addWidget(importSeries_);
  summary_ = new QLabel(this);
  summary_->setWordWrap(true);
  summary_->setTextFormat(Qt::RichText);
  layout->addWidget(summary_);
}

void ImportPanel::setSeries(const QString& folder, const std::vector<io::DicomSeriesInfo>& series) {
  folder_ = folder;
  series_ = series;
  table_->setRowCount(static_cast<int>(series.size()));
  for (int r = 0; r < static_cast<int>(series.size()); ++r) {
    const auto& s = series[static_cast<size_t>(r)];
    const QString study = QString::fromStdString(s.studyDescription.empty() ? s.studyDate : s.studyDescription);
    const QStringList cells{QString::fromStdString(s.patientName), study, QString::fromStdString(s.seriesNumber),
                            QString::fromStdString(s.seriesDescription), QString::number(s.sliceCount)};
    for (int c = 0; c < cells.size(); ++c) table_->setItem(r, c, new QTableWidgetItem(cells[c]));
    table_->item(r, 0)->setToolTip(QString::fromStdString(s.seriesUid));
  }
  if (!series.empty()) table_->selectRow(0);
}

QString ImportPanel::selectedSeriesUid() const {
  const auto rows = table_->selectionModel()->selectedRows();
  if (rows.isEmpty()) return {};
  const int r = rows.front().row();
  if (r < 0 || r >= static_cast<int>(series_.size())) return {};
  return QString::fromStdString(series_[static_cast<size_t>(r)].seriesUid);
}

void ImportPanel::setSummary(const QString& html) { summary_->setText(html); }

}  // namespace needlesteer::ui
