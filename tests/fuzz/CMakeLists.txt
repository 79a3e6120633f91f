# libFuzzer harnesses of the trust boundaries (design.md §8): the worker→host protocol, configs and
# overrides, transcripts, OpenAI HTTP replies. Built with clang and -DMOPS_BUILD_FUZZERS=ON (the
# sanitizer build of .ci/run); scripts/fuzz.sh runs each for a bounded time from corpus/<name>/.
foreach(name protocol config transcript openai)
  add_executable(mops_fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(mops_fuzz_${name} PRIVATE mops::framework nlohmann_json::nlohmann_json)
  target_compile_options(mops_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(mops_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(mops_fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/fuzz")
endforeach()
target_sources(mops_fuzz_openai PRIVATE "${PROJECT_SOURCE_DIR}/llm/openai/response.cpp")
