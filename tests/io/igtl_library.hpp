#pragma once
// Debian's OpenIGTLink 1.11, used directly by the tests as the other program at the end of the wire.
// Its headers are not warning-clean under -Wpedantic: this header marks them as system headers.
#pragma GCC system_header
#include <openigtlink/igtlMessageHeader.h>
#include <openigtlink/igtlPointMessage.h>
#include <openigtlink/igtlStatusMessage.h>
#include <openigtlink/igtlStringMessage.h>
#include <openigtlink/igtlTrackingDataMessage.h>
#include <openigtlink/igtlTransformMessage.h>
#include <openigtlink/igtl_util.h>
