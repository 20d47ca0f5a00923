# The simulated quadrotor: rigid body, rotors and motors, disturbances (paper eq. 35, wind),
# parameter mismatch and the sensor model. Double precision, host only: never linked into firmware.
add_library(windhover_plant
  disturbance.cpp
  mismatch.cpp
  plant.cpp
  rotor_model.cpp
  raw_sensors.cpp
  sensor_model.cpp
  wind.cpp)
target_include_directories(windhover_plant PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_plant PUBLIC Eigen3::Eigen windhover_hal_contracts)
target_compile_features(windhover_plant PUBLIC cxx_std_20)
windhover_strict_warnings(windhover_plant)
