# One target per layer; each folder's CMakeLists says what it may link.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(gl)
add_subdirectory(measure)
add_subdirectory(platform)
add_subdirectory(ui)
add_subdirectory(editor)
add_subdirectory(cli)
