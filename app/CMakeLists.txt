glassgrind_module(app PUBLIC glassgrind::sim glassgrind::render
  tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json CLI11::CLI11)
add_executable(glassgrind main.cpp)
target_link_libraries(glassgrind PRIVATE glassgrind::app glassgrind::warnings)
