hexflow_add_test(test_apps
  test_cli.cpp
  test_mesh_cli.cpp
  test_check_cli.cpp
  test_hostile_inputs.cpp
)
target_link_libraries(test_apps PRIVATE hexflow_cli nlohmann_json::nlohmann_json)

# Spawns the real binary (signals are per process).
hexflow_add_test(test_interrupt test_interrupt.cpp)
target_link_libraries(test_interrupt PRIVATE hexflow::engine hexflow::datasets)
target_compile_definitions(test_interrupt PRIVATE HEXFLOW_BIN="$<TARGET_FILE:hexflow>")
add_dependencies(test_interrupt hexflow)
