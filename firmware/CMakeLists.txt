# Flight code: pure libraries that build for every board (host and bare metal).
add_subdirectory(control)
add_subdirectory(protocol)
