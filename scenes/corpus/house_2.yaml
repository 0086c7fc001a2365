# A residential house (osrf/gazebo_models "House 2", x1.5 as its model.sdf), 12.7 × 9.8 × 7.2 m, alone
# on flat ground. Its lowest point is at z = -0.036 m in the model's own pose (not moved). The robot
# starts off its south-west corner, facing north-east (3.5 m outside its box). Mesh:
# scenes/models/house_2/house_2.dae.bz2 (CC-BY-3.0, see PROVENANCE.txt).
name: house_2
attribution: House 2 by Cole Biesemeyer and Nate Koenig (osrf/gazebo_models, CC-BY-3.0; see scenes/models/house_2/PROVENANCE.txt)
object:
  mesh: ../models/house_2/house_2.dae.bz2
  scale: 1.5
ground:
  height: 0
roi_margin: 1
start: [-7.6, -6.6, 0.6972]
