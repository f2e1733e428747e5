# tests of sim/io
