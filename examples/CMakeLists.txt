# examples/: small programs a user copies to write studies of their own.
add_executable(wheelset_characteristics wheelset_characteristics.cpp)
target_link_libraries(wheelset_characteristics PRIVATE simcar::simcar)
simcar_set_warnings(wheelset_characteristics)
# investigation/: the constructed geometry files (make_tracks DIR writes them again)
add_executable(make_tracks investigation/make_tracks.cpp)
target_link_libraries(make_tracks PRIVATE simcar::simcar)
simcar_set_warnings(make_tracks)
# run_scenario.cpp: the README's library example (load, change a field, run, print two peaks);
# the packaging test builds the same file against the installed package
add_executable(run_scenario run_scenario.cpp)
target_link_libraries(run_scenario PRIVATE simcar::simcar)
simcar_set_warnings(run_scenario)
