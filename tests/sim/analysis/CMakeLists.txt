# tests of sim/analysis
