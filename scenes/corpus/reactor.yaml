# A reactor cooling-tower stack, a hyperboloid shell open at the top (osrf/gazebo_models "Reactor"),
# 21.1 × 21.1 × 25.9 m, alone on flat ground. The robot starts south of it, facing north (3.5 m outside
# its box). Mesh: scenes/models/reactor/reactor.dae.bz2 (CC-BY-3.0, see PROVENANCE.txt).
name: reactor
attribution: Reactor by Nate Koenig (osrf/gazebo_models, CC-BY-3.0; see scenes/models/reactor/PROVENANCE.txt)
object:
  mesh: ../models/reactor/reactor.dae.bz2
ground:
  height: 0
roi_margin: 1
start: [0.0, -14.0, 1.5708]
