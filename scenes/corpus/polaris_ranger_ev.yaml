# A Polaris Ranger EV utility vehicle (osrf/gazebo_models; the whole mesh file once, yawed -90 deg as
# its chassis visual, X forward; its 9 submesh visuals sit within 7.5 cm of where Gazebo draws them, see
# PROVENANCE), 2.73 × 1.49 × 1.95 m, alone on flat ground. Its lowest point is at z = 0.014 m in the
# model's own pose (not moved). The robot starts off its north-east corner, facing south-west (3.5 m
# outside its box). Mesh: scenes/models/polaris_ranger_ev/polaris.dae.bz2 (CC-BY-3.0, see
# PROVENANCE.txt).
name: polaris_ranger_ev
attribution: Polaris Ranger EV by Cole Biesemeyer and Nate Koenig (osrf/gazebo_models, CC-BY-3.0; see scenes/models/polaris_ranger_ev/PROVENANCE.txt)
object:
  mesh: ../models/polaris_ranger_ev/polaris.dae.bz2
  rpy: [0, 0, -1.570796]
ground:
  height: 0
roi_margin: 1
start: [3.8, 3.2, -2.4474]
