# A fast-food restaurant with a tall sign (osrf/gazebo_models "Fast Food", x[3, 3, 2] and raised 3.159 m
# as its model.sdf), 25.2 × 16.6 × 11.1 m, alone on flat ground. Its lowest point is at z = -0.061 m in
# the model's own pose (not moved). The robot starts off its south-east corner, facing north-west (3.5 m
# outside its box). Mesh: scenes/models/fast_food/fast_food.dae.bz2 (CC-BY-3.0, see PROVENANCE.txt).
name: fast_food
attribution: Fast Food by Cole Biesemeyer and Nate Koenig (osrf/gazebo_models, CC-BY-3.0; see scenes/models/fast_food/PROVENANCE.txt)
object:
  mesh: ../models/fast_food/fast_food.dae.bz2
  scale: [3, 3, 2]
  position: [0, 0, 3.15931296]
ground:
  height: 0
roi_margin: 1
start: [13.5, -10.8, 2.5191]
