// Where the parts of a trial send their events (one JSON object each, written in order to
// events.jsonl; docs/outputs.md lists every type).
#pragma once

#include <functional>

#include "sim/run_writer.hpp"

namespace zerog {

using EventSink = std::function<void(Json)>;

}  // namespace zerog
