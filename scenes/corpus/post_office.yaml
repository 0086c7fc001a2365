# A post office (osrf/gazebo_models "Post office"), 10.4 × 7.3 × 3.9 m, alone on flat ground. The robot
# starts south of the middle of its long side, facing north (3.5 m outside its box). Mesh:
# scenes/models/post_office/post_office.dae.bz2 (CC-BY-3.0, see PROVENANCE.txt).
name: post_office
attribution: Post office by Nate Koenig (osrf/gazebo_models, CC-BY-3.0; see scenes/models/post_office/PROVENANCE.txt)
object:
  mesh: ../models/post_office/post_office.dae.bz2
ground:
  height: 0
roi_margin: 1
start: [0.0, -5.7, 1.5708]
