# A city bus (osrf/gazebo_models "Bus", OBJ in centimetres, x0.01 as its model.sdf), 2.7 × 12.5 × 3.7 m,
# alone on flat ground. The robot starts west of the middle of its long side, facing east (3.5 m outside
# its box). Mesh: scenes/models/bus/bus.obj.bz2 (CC-BY-3.0, see PROVENANCE.txt).
name: bus
attribution: Bus by Nate Koenig (osrf/gazebo_models, CC-BY-3.0; see scenes/models/bus/PROVENANCE.txt)
object:
  mesh: ../models/bus/bus.obj.bz2
  scale: 0.01
ground:
  height: 0
roi_margin: 1
start: [-4.9, -0.1, 0.0098]
