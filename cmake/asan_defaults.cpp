// Linked into the executables of a sanitizer build (MOPS_SANITIZE): the defaults of ASan and UBSan.
// Leak detection is off here: plugins are unloaded (dlclose) at exit, and what their libraries
// allocated at load time (libcurl's and Ceres' globals) is then reported as leaked from "unknown
// modules". The fuzzers, which load no plugins, keep it on (scripts/fuzz.sh).
extern "C" const char* __asan_default_options() { return "detect_leaks=0"; }
extern "C" const char* __ubsan_default_options() { return "print_stacktrace=1:halt_on_error=1"; }
