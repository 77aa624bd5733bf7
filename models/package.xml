<?xml version="1.0"?>
<package format="2">
  <name>ffsm_models</name>
  <version>0.1.0</version>
  <description>Free-floating 7-DOF space manipulator (Yan, Cui and Han, Table 1).</description>
  <maintainer email="ffsm@example.org">ffsm</maintainer>
  <license>BSD-3-Clause</license>
</package>
