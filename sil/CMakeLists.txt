# Software in the loop: the simulated plant, configuration files and the runners. Host only;
# never linked into a firmware image.
find_package(nlohmann_json 3 REQUIRED)
add_subdirectory(config)
add_subdirectory(plant)
add_subdirectory(sim)
add_subdirectory(compare)
add_subdirectory(can)
