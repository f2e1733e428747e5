# tests of sim/forces
