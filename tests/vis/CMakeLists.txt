# tests of vis/
