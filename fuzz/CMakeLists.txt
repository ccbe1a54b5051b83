# The libFuzzer target over scenario and state parsing (fuzz/fuzz_scenario_state.cpp). Built
# only with clang and -DCOOP_FUZZ=ON in its own build directory (scripts/fuzz.sh), which also
# adds -fsanitize=fuzzer-no-link,address,undefined to every coop target.
add_executable(fuzz_scenario_state fuzz_scenario_state.cpp)
target_link_libraries(fuzz_scenario_state PRIVATE coop_io coop_model)
target_link_options(fuzz_scenario_state PRIVATE -fsanitize=fuzzer)
