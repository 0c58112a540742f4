// Reads a receiver file (scenes/NAME.receiver.json, povcodec render --receiver) into the core's
// Receiver:
//   {"corner": [x, y, z], "u": [x, y, z], "v": [x, y, z], "normal": [x, y, z],
//    "bump": {"amplitude": A, "frequency": F}, "description": "..."}
// "bump" and "description" optional; receiver.h says what each means and which values it takes.
#pragma once

#include <string>

#include "povcodec/error.h"
#include "povcodec/render/receiver.h"

namespace povcodec::cli {

// Every fault is one line naming the file and the field: unreadable, not JSON, a missing or
// unknown key, a value of the wrong kind, geometry checkReceiver refuses.
Result<Receiver> readReceiverFile(const std::string& path);

}  // namespace povcodec::cli
