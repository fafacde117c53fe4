# Robot drivers: the simulator (a pure world/rendering library, then its components).
add_subdirectory(sim)
