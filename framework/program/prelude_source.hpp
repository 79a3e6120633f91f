#pragma once

namespace mops {
/// The text of prelude.py, compiled into the worker.
extern const char* const kPreludeSource;
}  // namespace mops
