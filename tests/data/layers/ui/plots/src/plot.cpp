// Violations 5 and 6: the plots include io and VTK. Allowed: the engine, the plots, Qt.
#include "needlesteer/engine/result.hpp"
#include "needlesteer/ui/plots/figure.hpp"
#include "needlesteer/io/recording/recording_reader.hpp"
#include <vtkPolyData.h>
#include <QImage>
