hexflow_add_test(test_apps
  test_cli.cpp
  test_mesh_cli.cpp
  test_check_cli.cpp
)
target_link_libraries(test_apps PRIVATE hexflow_cli nlohmann_json::nlohmann_json)
