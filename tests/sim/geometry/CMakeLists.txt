# tests of sim/geometry
