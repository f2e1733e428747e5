add_subdirectory(geometry)
add_subdirectory(forces)
add_subdirectory(analysis)
add_subdirectory(io)
