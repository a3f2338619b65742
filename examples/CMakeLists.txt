# examples/: small programs a user copies to write studies of their own.
add_executable(wheelset_characteristics wheelset_characteristics.cpp)
target_link_libraries(wheelset_characteristics PRIVATE simcar::simcar)
simcar_set_warnings(wheelset_characteristics)
