// Violation 3: imaging uses no other domain, here guidance. Allowed: imaging's own header, ITK.
#include "needlesteer/io/imaging/volume.hpp"
#include "needlesteer/io/guidance/guidance_session.hpp"
#include <itkImage.h>
