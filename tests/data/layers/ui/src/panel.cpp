// No violation: ui may include io, the engine and Qt.
#include "needlesteer/io/guidance/guidance_session.hpp"
#include "needlesteer/ui/main_window.hpp"
#include <QWidget>
