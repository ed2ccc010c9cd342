<?xml version="1.0"?>
<package format="2">
  <name>drake_dmp</name>
  <version>0.1.0</version>
  <description>Models of drake-dmp: a Rethink Baxter made of primitive shapes, table, cubes and scenarios.</description>
  <maintainer email="dev@drake-dmp.invalid">drake-dmp developers</maintainer>
  <license>BSD-3-Clause</license>
</package>
