# A fire station (osrf/gazebo_models "Fire Station"), bay doors on its north front,
# 21.5 × 11.9 × 11.4 m, alone on flat ground. The robot starts north of the middle of its front (bay
# doors), facing south (3.5 m outside its box). Mesh: scenes/models/fire_station/fire_station.dae.bz2
# (CC-BY-3.0, see PROVENANCE.txt).
name: fire_station
attribution: Fire Station by Louise Poubel and Cole Biesemeyer (osrf/gazebo_models, CC-BY-3.0; see scenes/models/fire_station/PROVENANCE.txt)
object:
  mesh: ../models/fire_station/fire_station.dae.bz2
ground:
  height: 0
roi_margin: 1
start: [0.0, 9.6, -1.5708]
